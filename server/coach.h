// The coaches: one secret token per team, and the rules of docs/protocol.md for their commands.
//
// Tokens are random 128-bit values (32 hex digits from std::random_device) unless given, are
// compared in constant time, and are never put in any message. The rules are applied to the
// Match on the match runner's thread (CoachDesk::execute): the Match's hooks decide what the
// referee allows and log every call, so every carried-out action is in the match log.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "server/protocol.h"
#include "sim/match/match.h"

namespace huddle::server {

class CoachTokens {
 public:
  // An empty token is replaced by a random one.
  CoachTokens(std::string home, std::string away);

  // The team whose token this is, or nullopt. Takes the same time for every token of a length.
  std::optional<int> team_of(std::string_view token) const;
  const std::string& token(int team) const { return tokens_.at(static_cast<std::size_t>(team)); }

  // 32 lower-case hex digits from std::random_device.
  static std::string random_token();

 private:
  std::array<std::string, 2> tokens_;
};

// What the runner sends back for one command.
struct CoachAnswer {
  std::string frame;          // ack, error or upload_result
  bool strategy_changed = false;       // the match info (playbook, weights) changed
  std::optional<std::string> source;  // the text of a playbook that replaced the team's
};

// Carries out a coach command of `team` on `match` (auth is the session's, not here).
CoachAnswer execute_coach_command(sim::match::Match& match, int team,
                                  const protocol::Command& command);

}  // namespace huddle::server
