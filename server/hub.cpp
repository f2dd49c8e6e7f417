#include "server/hub.h"

#include <algorithm>

namespace huddle::server {

void Hub::set_lanes(std::vector<LanePost> lanes) {
  lanes_.clear();
  for (LanePost& post : lanes) {
    lanes_.push_back(std::make_unique<Lane>());
    lanes_.back()->post = std::move(post);
  }
}

void Hub::join(const std::shared_ptr<Subscriber>& session, std::size_t lane) {
  Lane& l = *lanes_.at(lane);
  std::lock_guard lock(l.mutex);
  l.sessions.emplace_back(session.get(), session);
  l.size.store(l.sessions.size(), std::memory_order_relaxed);
}

void Hub::leave(const Subscriber* session) {
  for (const auto& lane : lanes_) {
    std::lock_guard lock(lane->mutex);
    auto& sessions = lane->sessions;
    const auto it = std::find_if(sessions.begin(), sessions.end(),
                                 [&](const auto& member) { return member.first == session; });
    if (it == sessions.end()) continue;
    sessions.erase(it);
    lane->size.store(sessions.size(), std::memory_order_relaxed);
    return;
  }
}

std::size_t Hub::size() const {
  std::size_t total = 0;
  for (const auto& lane : lanes_) total += lane->size.load(std::memory_order_relaxed);
  return total;
}

void Hub::live(const Lane& lane, Batch& out) {
  std::lock_guard lock(lane.mutex);
  for (const auto& member : lane.sessions) {
    if (auto s = member.second.lock()) out.push_back(std::move(s));
  }
}

Hub::Batch Hub::live() const {
  Batch all;
  for (const auto& lane : lanes_) live(*lane, all);
  return all;
}

// On the lane's thread. The sessions are taken under the lock and given the frame outside it: a
// session may leave (take the lock) when its last reference goes, at the end here included.
void Hub::deliver_all(Lane& lane, const Frame& frame, FrameKind kind) {
  Batch batch = std::move(lane.scratch);  // a session's deliver() never broadcasts, but moved
  live(lane, batch);                      // out, the scratch would survive one that did
  for (const auto& session : batch) session->deliver(frame, kind);
  batch.clear();
  lane.scratch = std::move(batch);
}

// Every lane but the first gets a copy of the frame: each session holds a reference to the frame
// it sends, and a thousand of them counted up and down on one count shared by two cores would
// move its cache line to and fro with every one.
void Hub::broadcast(const Frame& frame, FrameKind kind) {
  bool first = true;
  for (const auto& lane : lanes_) {
    if (lane->size.load(std::memory_order_relaxed) == 0) continue;
    Frame own = first ? frame : std::make_shared<const std::string>(*frame);
    first = false;
    lane->post([&l = *lane, own = std::move(own), kind] { deliver_all(l, own, kind); });
  }
}

void Hub::broadcast_by_role(const std::array<Frame, 3>& frames) {
  for (const auto& session : live()) {
    session->send(frames[role_index(session->team())], FrameKind::Message);
  }
}

std::vector<std::shared_ptr<Subscriber>> Hub::coaches(int team) const {
  Batch all = live();
  std::erase_if(all, [team](const auto& session) { return session->team() != team; });
  return all;
}

void Hub::shut_down_all() {
  for (const auto& session : live()) session->shut_down();
}

void Hub::drop_all() {
  for (const auto& session : live()) session->drop();
}

}  // namespace huddle::server
