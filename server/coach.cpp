#include "server/coach.h"

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic_json.h"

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

const char* kNotNow = "only at halftime or during a timeout";

protocol::Error not_allowed(std::string reason) { return {"not_allowed", std::move(reason)}; }

CoachAnswer refused(const protocol::Command& command, protocol::Error error) {
  return {protocol::error(command.id, error), false, std::nullopt, error.code};
}

CoachAnswer answer(const protocol::Command& command, const sim::match::CoachResult& result,
                   bool changes_strategy) {
  if (!result.accepted) return refused(command, not_allowed(result.reason));
  return {protocol::ack(command.id, protocol::command_name(command.body)), changes_strategy,
          std::nullopt, ""};
}

// The refusal of a strategy change now, in the protocol's words, or "".
std::string strategy_refusal(const sim::match::Match& match, int team) {
  if (match.coach_permissions(team).change_strategy) return "";
  if (match.finished()) return "the game is over";
  return std::string("strategy changes are allowed ") + kNotNow;
}

bool has_play(const ir::Playbook& playbook, std::string_view name) {
  return std::any_of(playbook.plays.begin(), playbook.plays.end(),
                     [&](const ir::Play& p) { return p.name == name; });
}

// An upload refused before compiling: logged as refused, with the reason.
CoachAnswer refuse_upload(sim::match::Match& match, int team, const protocol::Command& command) {
  std::string refusal = strategy_refusal(match, team);
  match.replace_playbook(team, nullptr);  // logged as refused, with the Match's reason
  if (refusal.empty()) {
    // Allowed by now, but not when it arrived (the hub's permissions lag a tick).
    refusal = std::string(
        "strategy changes were not allowed when the upload arrived; send it "
        "again");
  }
  return refused(command, not_allowed(std::move(refusal)));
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
  if (!result.accepted) {
    return {protocol::upload_result(id, false, upload.diagnostics,
                                    result.reason + "; the running playbook stays"),
            false, std::nullopt, ""};
  }
  return {protocol::upload_result(id, true, upload.diagnostics, ""), true, std::move(source), ""};
}

CoachAnswer execute_coach_command(sim::match::Match& match, int team,
                                  const protocol::Command& command) {
  if (std::holds_alternative<protocol::UploadPlaybook>(command.body)) {
    return refuse_upload(match, team, command);
  }
  if (std::holds_alternative<protocol::Timeout>(command.body)) {
    return answer(command, match.request_timeout(team), false);
  }
  if (std::holds_alternative<protocol::Resume>(command.body)) {
    return answer(command, match.resume(team), false);
  }
  if (const auto* body = std::get_if<protocol::ForcePlay>(&command.body)) {
    // A refused call is logged with its play name clipped: a name no playbook has is
    // refused whatever its length.
    if (std::string refusal = strategy_refusal(match, team); !refusal.empty()) {
      match.force_play(team, protocol::clip(body->play));  // logged as refused
      return refused(command, not_allowed(std::move(refusal)));
    }
    const ir::Playbook& playbook = match.playbook(team);
    if (!has_play(playbook, body->play)) {
      const sim::match::CoachResult result = match.force_play(team, protocol::clip(body->play));
      return refused(command, {"unknown_play", result.reason});
    }
    return answer(command, match.force_play(team, body->play), false);
  }
  if (const auto* body = std::get_if<protocol::SetWeights>(&command.body)) {
    const ir::Playbook& playbook = match.playbook(team);
    std::vector<double> weights;
    for (const ir::Play& play : playbook.plays) weights.push_back(play.weight);
    if (std::string refusal = strategy_refusal(match, team); !refusal.empty()) {
      match.set_weights(team, weights);  // logged as refused
      return refused(command, not_allowed(std::move(refusal)));
    }
    // Not a structured binding: clang 14 (the fuzz preset) cannot capture one in a lambda.
    for (const auto& entry : body->weights) {
      const std::string& name = entry.first;
      const double weight = entry.second;
      const auto it = std::find_if(playbook.plays.begin(), playbook.plays.end(),
                                   [&](const ir::Play& p) { return p.name == name; });
      if (it == playbook.plays.end()) {
        return refused(command, {"unknown_play",
                                 "no play `" + protocol::clip(name) + "` in " + playbook.source});
      }
      weights[static_cast<std::size_t>(it - playbook.plays.begin())] = weight;
    }
    return answer(command, match.set_weights(team, weights), true);
  }
  return refused(command, {"unknown_type", "`auth` is not a team command"});
}

}  // namespace huddle::server
