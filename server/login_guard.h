// The guard against guessing coach tokens: failed logins counted per address, with a backoff.
// After the k-th consecutive failure from an address, its next logins are refused without
// checking the token for min(0.1 s * 2^(k-1), 30 s); a success resets the address. One guard is
// shared by every session of a server (Context), so opening more connections does not buy more
// guesses. Thread-safe. Beast-free.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

namespace huddle::server {

class LoginGuard {
 public:
  using Clock = std::chrono::steady_clock;

  static constexpr double kFirstBackoffSeconds = 0.1;
  static constexpr double kMaxBackoffSeconds = 30;
  // Addresses remembered at most; past it, those whose backoff is over are forgotten.
  static constexpr std::size_t kMaxAddresses = 4096;

  // The s that `address` must still wait before a login is checked, or nullopt: check it.
  std::optional<double> wait(const std::string& address, Clock::time_point now = Clock::now());
  // A login from `address` with a wrong token; returns the consecutive failures so far.
  int failed(const std::string& address, Clock::time_point now = Clock::now());
  void succeeded(const std::string& address);

  // The backoff after the k-th consecutive failure, s.
  static double backoff_seconds(int failures);

 private:
  struct Entry {
    int failures = 0;
    Clock::time_point until;  // logins before this are refused unchecked
  };
  std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace huddle::server
