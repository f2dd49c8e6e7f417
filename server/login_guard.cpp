#include "server/login_guard.h"

#include <algorithm>
#include <cmath>

namespace huddle::server {

double LoginGuard::backoff_seconds(int failures) {
  if (failures <= 0) return 0;
  return std::min(kFirstBackoffSeconds * std::ldexp(1.0, std::min(failures - 1, 30)),
                  kMaxBackoffSeconds);
}

std::optional<double> LoginGuard::wait(const std::string& address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(address);
  if (it == entries_.end() || now >= it->second.until) return std::nullopt;
  return std::chrono::duration<double>(it->second.until - now).count();
}

int LoginGuard::failed(const std::string& address, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (entries_.size() >= kMaxAddresses && !entries_.contains(address)) {
    std::erase_if(entries_, [now](const auto& entry) { return entry.second.until <= now; });
  }
  Entry& entry = entries_[address];
  ++entry.failures;
  entry.until = now + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(backoff_seconds(entry.failures)));
  return entry.failures;
}

void LoginGuard::succeeded(const std::string& address) {
  std::lock_guard lock(mutex_);
  entries_.erase(address);
}

}  // namespace huddle::server
