#include "server/hub.h"

namespace huddle::server {

namespace {
std::size_t role_index(int team) { return team == 0 ? 1 : team == 1 ? 2 : 0; }
}  // namespace

void Hub::set_lanes(std::vector<LanePost> lanes) {
  std::lock_guard lock(mutex_);
  lanes_ = std::move(lanes);
}

void Hub::join(const std::shared_ptr<Subscriber>& session, std::size_t lane) {
  std::lock_guard lock(mutex_);
  sessions_[session.get()] = Member{session, lane};
}

void Hub::leave(const Subscriber* session) {
  std::lock_guard lock(mutex_);
  sessions_.erase(session);
}

std::size_t Hub::size() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

std::vector<std::shared_ptr<Subscriber>> Hub::live() const {
  std::vector<std::weak_ptr<Subscriber>> weak;
  {
    std::lock_guard lock(mutex_);
    weak.reserve(sessions_.size());
    for (const auto& [raw, member] : sessions_) weak.push_back(member.session);
  }
  std::vector<std::shared_ptr<Subscriber>> strong;
  strong.reserve(weak.size());
  for (const auto& w : weak) {
    if (auto s = w.lock()) strong.push_back(std::move(s));
  }
  return strong;
}

std::vector<Hub::Batch> Hub::live_by_lane() const {
  std::vector<std::pair<std::weak_ptr<Subscriber>, std::size_t>> weak;
  std::size_t lanes = 0;
  {
    std::lock_guard lock(mutex_);
    lanes = lanes_.size();
    weak.reserve(sessions_.size());
    for (const auto& [raw, member] : sessions_) weak.emplace_back(member.session, member.lane);
  }
  std::vector<Batch> batches(lanes);
  for (const auto& [w, lane] : weak) {
    if (auto s = w.lock(); s && lane < lanes) batches[lane].push_back(std::move(s));
  }
  return batches;
}

void Hub::broadcast(const Frame& frame, FrameKind kind) {
  std::vector<Batch> batches = live_by_lane();
  for (std::size_t lane = 0; lane < batches.size(); ++lane) {
    if (batches[lane].empty()) continue;
    lanes_[lane]([batch = std::move(batches[lane]), frame, kind] {
      for (const auto& session : batch) session->deliver(frame, kind);
    });
  }
}

void Hub::broadcast_by_role(const std::array<Frame, 3>& frames) {
  for (const auto& session : live()) {
    session->send(frames[role_index(session->team())], FrameKind::Message);
  }
}

void Hub::shut_down_all() {
  for (const auto& session : live()) session->shut_down();
}

void Hub::drop_all() {
  for (const auto& session : live()) session->drop();
}

void Hub::set_match_info(std::string json) {
  std::lock_guard lock(mutex_);
  match_info_ = std::move(json);
}

std::string Hub::match_info() const {
  std::lock_guard lock(mutex_);
  return match_info_;
}

void Hub::set_playbook(int team, std::string source, std::string path) {
  std::lock_guard lock(mutex_);
  playbooks_.at(static_cast<std::size_t>(team)) = {std::move(source), std::move(path)};
}

std::pair<std::string, std::string> Hub::playbook(int team) const {
  std::lock_guard lock(mutex_);
  return playbooks_.at(static_cast<std::size_t>(team));
}

void Hub::set_allowed(std::array<std::vector<std::string>, 3> allowed) {
  std::lock_guard lock(mutex_);
  allowed_ = std::move(allowed);
}

std::vector<std::string> Hub::allowed(int team) const {
  std::lock_guard lock(mutex_);
  return allowed_[role_index(team)];
}

void Hub::set_latest_state(Frame frame) {
  std::lock_guard lock(mutex_);
  latest_state_ = std::move(frame);
}

Frame Hub::latest_state() const {
  std::lock_guard lock(mutex_);
  return latest_state_;
}

}  // namespace huddle::server
