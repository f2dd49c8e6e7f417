#include "server/connection_limits.h"

namespace huddle::server {

std::shared_ptr<void> ConnectionLimits::admit(const std::string& address) {
  {
    std::lock_guard lock(mutex_);
    std::size_t& open = open_[address];
    if (per_address_ > 0 && open >= per_address_) {
      if (open == 0) open_.erase(address);
      return nullptr;
    }
    ++open;
  }
  // The slot points at the limits (which outlive every session) and its deleter gives the
  // place back.
  return std::shared_ptr<void>(static_cast<void*>(this), [address](void* limits) {
    static_cast<ConnectionLimits*>(limits)->release(address);
  });
}

std::size_t ConnectionLimits::open(const std::string& address) const {
  std::lock_guard lock(mutex_);
  const auto it = open_.find(address);
  return it == open_.end() ? 0 : it->second;
}

void ConnectionLimits::release(const std::string& address) {
  std::lock_guard lock(mutex_);
  const auto it = open_.find(address);
  if (it == open_.end()) return;
  if (--it->second == 0) open_.erase(it);
}

}  // namespace huddle::server
