// What every session of one server shares: plain references, owned by the Server (serve.cpp),
// which outlives every session.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "server/board.h"
#include "server/coach.h"
#include "server/connection_limits.h"
#include "server/hub.h"
#include "server/login_guard.h"
#include "server/match_runner.h"

namespace boost::asio::ssl {
class context;
}

namespace huddle::server {

struct Context {
  Hub& hub;      // the sessions
  Board& board;  // the match's published facts
  MatchRunner& runner;
  const CoachTokens& tokens;
  ConnectionLimits& limits;
  std::filesystem::path web_root;  // canonical
  std::filesystem::path log_dir;
  // Origins (`scheme://host[:port]`, lower case) whose pages may open the WebSocket besides the
  // server's own (--allow-origin).
  std::vector<std::string> allowed_origins;
  std::chrono::milliseconds http_idle_timeout{30000};  // ServeOptions::idle_timeout_seconds
  boost::asio::ssl::context* tls = nullptr;            // null: plain HTTP and WebSocket
  LoginGuard& logins;  // failed coach logins per address, shared by every session
};

}  // namespace huddle::server
