// The coaches: one secret token per team, and the rules of docs/protocol.md for their commands.
//
// Tokens are random 128-bit values (32 hex digits from std::random_device) unless given, are
// compared in constant time, and are never put in any message. The commands are carried out on
// the Match on the match runner's thread (execute_coach_command, install_upload): the Match's
// hooks check each call once and log it, so every action is in the match log, refused ones too
// (with their client text clipped: sim::match::clip_text), and a refusal's kind is the error's
// code. An upload is compiled first, off the match thread (compile_upload, on the runner's
// compiler thread), whenever it arrives: the match thread installs the finished IR or refuses it.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "compiler/diag/warning_policy.h"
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
  std::string frame;                  // ack, error or upload_result
  bool strategy_changed = false;      // the match info (playbook, weights) changed
  std::optional<std::string> source;  // the text of a playbook that replaced the team's
  std::string refusal;                // the error's code when refused, else ""
};

// Carries out a coach command of `team` on `match`: timeout, resume, force_play, set_weights,
// freeze_weights, reset_weights (auth is the session's; an upload is compiled, then
// install_upload'ed). The match checks it and logs it; a refusal is answered with an `error` whose
// code is the match's refusal.
CoachAnswer execute_coach_command(sim::match::Match& match, int team,
                                  const protocol::Command& command);

// An uploaded playbook, compiled. Needs no match: runs on any thread.
struct CompiledUpload {
  std::shared_ptr<const ir::Playbook> playbook;  // null when the source has errors
  std::string diagnostics;                       // the document of `huddle check --format=json`
};
// `file_name`: the name the diagnostics give the source (the team's current playbook's).
CompiledUpload compile_upload(const std::string& file_name, const std::string& source,
                              const diag::WarningPolicy& warnings = {});

// The answer to an upload whose source has errors (any thread: the match is not touched).
CoachAnswer failed_upload(std::optional<double> id, const CompiledUpload& upload);
// Installs a compiled upload (with a playbook) for `team`, the Match re-checking that strategy
// changes are still allowed; answers `command` (the upload, `source` its text).
CoachAnswer install_upload(sim::match::Match& match, int team, std::optional<double> id,
                           const CompiledUpload& upload, std::string source);

}  // namespace huddle::server
