// The viewer protocol (docs/protocol.md, version 3): the only JSON of the server. Commands are
// parsed into typed structs with precise errors; every server message is serialised here, once,
// and shared as an immutable string by every session that sends it. The `state` and `events`
// messages are the match's own records (sim/match/records.h), written by the log's codec.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "sim/match/match.h"

namespace huddle::server::protocol {

// 3: the state and events messages are the log's records (docs/protocol.md, Versioning).
inline constexpr int kVersion = 3;
// The largest frame a client may send; larger ones close the connection with 1009.
inline constexpr std::size_t kMaxMessageBytes = 65536;
inline constexpr std::string_view kTooBigReason = "message too big (limit 65536 bytes)";
// Client text (a play name, a command type) put into a message, an error, the match log or
// stderr is clipped to this many bytes: a 60 KB name must not be echoed to anyone.
inline constexpr std::size_t kClipBytes = sim::match::kClipBytes;
// An upload_result carries at most this many diagnostics (the count of the rest says how many
// were left off), each message clipped to kDiagnosticBytes: a reply stays small.
inline constexpr std::size_t kMaxDiagnostics = 100;
inline constexpr std::size_t kDiagnosticBytes = 1024;

// `text` when it has at most `limit` bytes; else its first bytes up to `limit`, cut at a UTF-8
// character boundary, then "…" and the original length ("Pressur… (61440 bytes)").
std::string clip(std::string_view text, std::size_t limit = kClipBytes);

// --- client -> server -------------------------------------------------------------------------

struct Auth {
  std::string token;
};
struct Timeout {};
struct ForcePlay {
  std::string play;
};
struct SetWeights {
  std::vector<std::pair<std::string, double>> weights;  // play name -> weight, as sent
};
struct UploadPlaybook {
  std::string source;
};
struct Resume {};
// ADAPT (docs/language.md): stop or restart the learning of the team's weights.
struct FreezeWeights {
  bool frozen = true;
};
// ADAPT: the weights back to the playbook's, forgetting what was learnt.
struct ResetWeights {};

using CommandBody = std::variant<Auth, Timeout, ForcePlay, SetWeights, UploadPlaybook, Resume,
                                 FreezeWeights, ResetWeights>;

struct Command {
  std::optional<double> id;  // echoed in the answer
  CommandBody body;
};

// The name of a command as the protocol spells it ("auth", "timeout", …).
std::string_view command_name(const CommandBody& body);

// A refusal: the `error` message's code and message.
struct Error {
  std::string code;  // bad_json, binary_frame, unknown_type, bad_field, not_authorised, busy, …
  std::string message;
  // When the same command may succeed after a wait (a login during the backoff), the wait, s:
  // sent as `retry_after`, so a client can retry without reading the message.
  std::optional<double> retry_after_seconds = std::nullopt;
};

struct ParseResult {
  std::optional<Command> command;  // set on success
  std::optional<double> id;        // the id, when it could be read, also on failure
  Error error;                     // when !command
};

// Parses one text frame.
ParseResult parse_command(std::string_view text);

// --- server -> client -------------------------------------------------------------------------

// Who a client is: a spectator or the coach of a team.
struct Role {
  int team = -1;  // -1: spectator
  bool coach() const { return team >= 0; }
};

// What the match is, for `hello` and GET /api/match: built from the Match on its thread.
std::string match_info_json(const sim::match::Match& match, double state_rate);

// The commands a client with `permissions` may send now (a spectator: only auth);
// freeze_weights and reset_weights beside set_weights only when the team's playbook `adapts`
// (has an ADAPT line: the match refuses them otherwise).
std::vector<std::string> allowed_commands(const Role& role,
                                          const sim::match::CoachPermissions* permissions,
                                          bool adapts = false);

std::string hello(const Role& role, double state_rate, std::string_view match_info,
                  std::span<const std::string> allowed);
// The match object again, after a coach changed it (weights, a new playbook): its plays,
// roles and regions as hello's.
std::string match_update(std::string_view match_info);
std::string allowed(std::span<const std::string> allowed, std::string_view phase);

// A state frame: the state record with the frame's number and `sent_at`, the server's wall clock
// (s since the Unix epoch) when it was serialised, for measuring delivery delay.
std::string state(std::int64_t seq, const sim::match::StateRecord& record, double sent_at);
// The events of one tick, in log order, as one message (never empty: the caller sends none).
std::string events(std::span<const sim::match::EventRecord> events);
std::string ack(std::optional<double> id, std::string_view command);
std::string error(std::optional<double> id, const Error& error);
// `diagnostics_json` is the document of `huddle check --format=json` (cut to kMaxDiagnostics,
// with `omitted`: how many were left off); `message` (optional) says why a playbook without
// errors was still refused, and `refusal` (optional) the match's kind of refusal
// (`not_allowed`, `bad_playbook`: an error's codes).
std::string upload_result(std::optional<double> id, bool ok, std::string_view diagnostics_json,
                          std::string_view message, std::string_view refusal = {});
// To every other coach connection of `team` when one more authenticates: `coaches` of them now.
std::string coach_joined(int team, std::size_t coaches);

// --- HTTP API ---------------------------------------------------------------------------------

std::string http_error(std::string_view message);
std::string playbook_json(int team, std::string_view source, std::string_view path);
struct LogFile {
  std::string name;
  std::uint64_t bytes = 0;
};
std::string logs_json(std::span<const LogFile> logs);

// "playing", "half_time", … (the log's names of referee::GamePhase).
std::string phase_name(sim::referee::GamePhase phase);

}  // namespace huddle::server::protocol
