#include "server/coach.h"

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic_json.h"
#include "sim/match/record_names.h"

namespace huddle::server {

namespace {

// Equal strings, in time that depends on the lengths only.
bool constant_time_equal(std::string_view a, std::string_view b) {
  const std::size_t n = std::max(a.size(), b.size());
  unsigned difference = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    difference |= static_cast<unsigned>(x ^ y);
  }
  return difference == 0;
}

CoachAnswer refused(const protocol::Command& command, protocol::Error error) {
  return {protocol::error(command.id, error), false, std::nullopt, error.code};
}

// The match's answer in the protocol's terms: an ack, or an error whose code is the match's
// refusal (the same names: record_names.h).
CoachAnswer answer(const protocol::Command& command, const sim::match::CoachResult& result,
                   bool changes_strategy) {
  if (!result.accepted) {
    return refused(command, {std::string(sim::match::name(result.refusal)), result.reason});
  }
  return {protocol::ack(command.id, protocol::command_name(command.body)), changes_strategy,
          std::nullopt, ""};
}

}  // namespace

CoachTokens::CoachTokens(std::string home, std::string away)
    : tokens_{home.empty() ? random_token() : std::move(home),
              away.empty() ? random_token() : std::move(away)} {}

std::optional<int> CoachTokens::team_of(std::string_view token) const {
  // Both comparisons always run, so the time does not tell which team's token was close.
  const bool home = constant_time_equal(token, tokens_[0]);
  const bool away = constant_time_equal(token, tokens_[1]);
  if (token.empty()) return std::nullopt;
  if (home) return 0;
  if (away) return 1;
  return std::nullopt;
}

std::string CoachTokens::random_token() {
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  token.reserve(32);
  for (int word = 0; word < 4; ++word) {
    std::uint32_t bits = device();
    for (int nibble = 0; nibble < 8; ++nibble) {
      token.push_back(kHex[bits & 0xF]);
      bits >>= 4;
    }
  }
  return token;
}

CompiledUpload compile_upload(const std::string& file_name, const std::string& source,
                              const diag::WarningPolicy& warnings) {
  diag::SourceManager sources;
  const diag::FileId file = sources.add(file_name, source);
  compiler::CompileOutput output = compiler::compile(sources, file, warnings);
  CompiledUpload compiled;
  compiled.diagnostics =
      diag::render_json(output.diagnostics.all(), sources, {file}, warnings, output.silenced);
  if (output.playbook) {
    compiled.playbook = std::make_shared<const ir::Playbook>(std::move(*output.playbook));
  }
  return compiled;
}

CoachAnswer failed_upload(std::optional<double> id, const CompiledUpload& upload) {
  return {protocol::upload_result(id, false, upload.diagnostics,
                                  "the playbook has errors; the running playbook stays"),
          false, std::nullopt, ""};
}

CoachAnswer install_upload(sim::match::Match& match, int team, std::optional<double> id,
                           const CompiledUpload& upload, std::string source) {
  if (!upload.playbook) return failed_upload(id, upload);
  const sim::match::CoachResult result = match.replace_playbook(team, upload.playbook);
  if (!result.accepted) {  // the match's reason: not allowed now, or another TEAM
    return {protocol::upload_result(id, false, upload.diagnostics,
                                    result.reason + "; the running playbook stays",
                                    sim::match::name(result.refusal)),
            false, std::nullopt, ""};
  }
  return {protocol::upload_result(id, true, upload.diagnostics, ""), true, std::move(source), ""};
}

CoachAnswer execute_coach_command(sim::match::Match& match, int team,
                                  const protocol::Command& command) {
  // The match checks every call (match.h), once; this only translates.
  if (std::holds_alternative<protocol::Timeout>(command.body)) {
    return answer(command, match.request_timeout(team), false);
  }
  if (std::holds_alternative<protocol::Resume>(command.body)) {
    return answer(command, match.resume(team), false);
  }
  if (const auto* body = std::get_if<protocol::ForcePlay>(&command.body)) {
    return answer(command, match.force_play(team, body->play), false);
  }
  if (const auto* body = std::get_if<protocol::SetWeights>(&command.body)) {
    std::vector<sim::match::PlayWeight> weights;
    for (const auto& [play, weight] : body->weights) weights.push_back({play, weight});
    return answer(command, match.set_weights(team, weights), true);
  }
  // Freezing and resetting change the learnt weights, which the state records carry, not the
  // playbook's, which the match info does: no match update.
  if (const auto* body = std::get_if<protocol::FreezeWeights>(&command.body)) {
    return answer(command, match.freeze_weights(team, body->frozen), false);
  }
  if (std::holds_alternative<protocol::ResetWeights>(command.body)) {
    return answer(command, match.reset_weights(team), false);
  }
  // Uploads are compiled first and installed by install_upload; auth is the session's.
  return refused(command, {"unknown_type", "`" + std::string(protocol::command_name(command.body)) +
                                               "` is not a command the match carries out"});
}

}  // namespace huddle::server
