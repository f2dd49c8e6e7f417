// How many connections the server takes: at most `per_address` at once from one IP address
// (HTTP and WebSocket alike), and at most `viewers` WebSockets in all. A connection over either
// limit is answered with 503 and the reason (routes.cpp, http_session.cpp), so one client can
// neither take every descriptor nor crowd the other viewers out. Thread-safe, Beast-free.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace huddle::server {

class ConnectionLimits {
 public:
  // 0: no limit.
  ConnectionLimits(std::size_t per_address, std::size_t viewers)
      : per_address_(per_address), viewers_(viewers) {}

  // A slot for one more connection from `address`, held for the connection's life (the
  // WebSocket it upgrades to keeps it); null when the address already has `per_address`.
  std::shared_ptr<void> admit(const std::string& address);

  std::size_t per_address() const { return per_address_; }
  std::size_t viewers() const { return viewers_; }
  // Connections open from `address` now.
  std::size_t open(const std::string& address) const;

 private:
  void release(const std::string& address);

  std::size_t per_address_;
  std::size_t viewers_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, std::size_t> open_;  // guarded; no entry for 0
};

}  // namespace huddle::server
