// What every session of one server shares: plain references, owned by the Server (serve.cpp),
// which outlives every session.
#pragma once

#include <filesystem>

#include "server/coach.h"
#include "server/hub.h"
#include "server/login_guard.h"
#include "server/match_runner.h"

namespace huddle::server {

struct Context {
  Hub& hub;
  MatchRunner& runner;
  const CoachTokens& tokens;
  std::filesystem::path web_root;  // canonical
  std::filesystem::path log_dir;
  LoginGuard& logins;  // failed coach logins per address, shared by every session
};

}  // namespace huddle::server
