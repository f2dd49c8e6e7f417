#include "server/board.h"

namespace huddle::server {

void Board::set_match_info(std::string json) {
  std::lock_guard lock(mutex_);
  match_info_ = std::move(json);
}

std::string Board::match_info() const {
  std::lock_guard lock(mutex_);
  return match_info_;
}

void Board::set_playbook(int team, std::string source, std::string path) {
  std::lock_guard lock(mutex_);
  playbooks_.at(static_cast<std::size_t>(team)) = {std::move(source), std::move(path)};
}

std::pair<std::string, std::string> Board::playbook(int team) const {
  std::lock_guard lock(mutex_);
  return playbooks_.at(static_cast<std::size_t>(team));
}

void Board::set_allowed(std::array<std::vector<std::string>, 3> allowed) {
  std::lock_guard lock(mutex_);
  allowed_ = std::move(allowed);
}

std::vector<std::string> Board::allowed(int team) const {
  std::lock_guard lock(mutex_);
  return allowed_[role_index(team)];
}

void Board::set_latest_state(Frame frame) {
  std::lock_guard lock(mutex_);
  latest_state_ = std::move(frame);
}

Frame Board::latest_state() const {
  std::lock_guard lock(mutex_);
  return latest_state_;
}

}  // namespace huddle::server
