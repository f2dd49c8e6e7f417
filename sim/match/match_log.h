// The match log: JSON Lines, one record per line, versioned (docs/log.md is the contract). What
// a match writes and what its metrics are computed from. This header is plain data and the
// writer/reader API; the JSON itself lives in match_log_json.cpp (nlohmann-json stays there).
//
//   {"type":"header", ...}   first line: log_version, configuration, seed, playbooks (IR hashes)
//   {"type":"state", ...}    the true and believed state, every 1/state_rate seconds
//   {"type":"event", ...}    as they happen: goals, play/role/leader changes, fallbacks, ...
//   {"type":"end", ...}      last line: final score, counts, network statistics
//
// Deterministic: records are written in the order the match produces them, object keys in a
// fixed order, numbers by std::to_chars (exact, locale-free). Positions are rounded to 0.1 mm,
// angles to 0.1 mrad and times to 1 µs: the log is for reading and analysis, not for restarting
// the simulation bit for bit (the seed and configuration do that).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace huddle::sim::match {

// Bump on any change of a record's meaning or shape, and say what changed in docs/log.md. A key
// added to a record stays within the version (readers skip keys they do not know), and the
// reader accepts the record without it: docs/log.md lists those.
inline constexpr int kLogVersion = 1;

// A position with a heading, as the log writes it: [x, y, heading].
struct LogPose {
  double x = 0;        // m
  double y = 0;        // m
  double heading = 0;  // rad
};

struct LogPoint {
  double x = 0;  // m
  double y = 0;  // m
};

// One robot in a state record.
struct LogRobot {
  int team = 0;
  int number = 1;
  bool active = true;                   // on the field (not penalised, not crashed)
  LogPose pose;                         // the true pose
  LogPose belief;                       // the agent's own pose estimate
  std::optional<LogPoint> ball_belief;  // the agent's fused ball estimate, when it knows one
  std::string play;                     // the play the agent runs ("" when none)
  std::string role;                     // its role ("" when none)
  std::string action;     // the behaviour layer's action type of this tick ("" when none)
  bool fallback = false;  // running the default play for want of a broadcast
  int leader = -1;        // the robot whose assignment it follows; -1: none
};

struct LogState {
  double time = 0;    // s, match time
  std::string phase;  // referee::to_string(GamePhase)
  int half = 1;
  double half_time_left = 0;  // s of play left in the half
  double game_time_left = 0;  // s of play left in the game
  std::array<int, 2> score = {0, 0};
  LogPoint ball;                 // the true ball
  std::vector<LogRobot> robots;  // (team, number) order
};

// A value in an event: null, a flag, an integer, a number, a name, or a list of numbers (a
// position [x, y], a score [home, away]). Integers and doubles are kept apart so that a count
// reads back as an integer; a list reads back as doubles.
using LogValue =
    std::variant<std::monostate, bool, std::int64_t, double, std::string, std::vector<double>>;

struct LogField {
  std::string key;
  LogValue value;
};

// An event: its kind ("goal", "role_change", …: the list is in docs/log.md), match time, and
// its fields in the order written. Every kind's fields are fixed by docs/log.md.
struct LogEvent {
  double time = 0;  // s, match time
  std::string kind;
  std::vector<LogField> fields;

  // The field of that key, or nullptr.
  const LogValue* find(std::string_view key) const;
  // Typed reads with a fallback for a missing field or another type (an integer reads as a
  // double too).
  std::int64_t integer(std::string_view key, std::int64_t otherwise = -1) const;
  double number(std::string_view key, double otherwise = 0) const;
  std::string_view text(std::string_view key) const;  // "" when missing
  bool flag(std::string_view key) const;              // false when missing
};

// A role's REGION as the IR has it: field-relative, in the team's own frame (-1..1 each way,
// x towards the opponents' goal; docs/log.md).
struct LogRegion {
  double x0 = -1, y0 = -1, x1 = 1, y1 = 1;
};

// One team as the header describes it.
struct LogTeam {
  int team = 0;
  std::string name;     // the playbook's file name
  std::string ir_hash;  // FNV-1a 64 of ir::to_json_text(playbook), 16 lower-case hex digits
  std::string scheme;   // "plays", "utility", "greedy": the scheme it runs
  int team_size = 0;
  std::string default_play;
  std::vector<std::string> plays;  // the playbook's plays, in its order
  std::vector<std::string> roles;  // every role, in the IR's order
  // regions[i] is the REGION of roles[i]. Written by every match; empty when read from a log
  // written before the header carried them (the reader accepts both), and not written when empty.
  std::vector<LogRegion> regions;
};

// What metrics need of the header; the configuration object is kept as its JSON text.
struct LogHeader {
  int log_version = kLogVersion;
  std::uint64_t seed = 0;
  std::string profile;
  int team_size = 0;
  double half_seconds = 0;  // s of play per half
  double step_seconds = 0;  // s, the tick
  double state_rate = 0;    // Hz, state records per second of match time
  std::array<LogTeam, 2> teams;
  // The header's "configuration" object as compact JSON (written: as given to the writer; read
  // back: re-serialised, keys in the order written).
  std::string configuration_json;
};

// One team's radio over the match (net::TeamNetworkStats).
struct LogNetwork {
  std::int64_t sent = 0;         // broadcasts accepted
  std::int64_t rate_capped = 0;  // broadcasts refused by the sender's rate cap
  std::int64_t delivered = 0;    // per-receiver copies delivered
  std::int64_t lost = 0;         // copies lost at random
  std::int64_t blacked_out = 0;  // copies lost to a scripted outage
  std::int64_t overflowed = 0;   // copies dropped for want of room in flight
  double mean_latency = 0;       // s, of delivered copies
};

struct LogEnd {
  double time = 0;  // s, match time at the end
  std::array<int, 2> score = {0, 0};
  std::int64_t ticks = 0;          // match ticks run
  std::int64_t physics_steps = 0;  // of those, ticks in which physics stepped (ball in play)
  bool finished = false;           // the match reached full time (false: stopped early)
  std::array<LogNetwork, 2> network;
};

// A whole log read back.
struct MatchLog {
  LogHeader header;
  std::vector<LogState> states;
  std::vector<LogEvent> events;
  std::optional<LogEnd> end;  // missing when the log was cut off
};

// Where the writer puts each line (without its newline; the sink adds it). Implementations must
// not throw across the match: a file sink records a failure and reports it afterwards.
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write_line(std::string_view line) = 0;
};

// Keeps the whole log in memory (tests, `huddle run`, which computes metrics from it).
class StringLogSink final : public LogSink {
 public:
  void write_line(std::string_view line) override {
    text_.append(line);
    text_.push_back('\n');
  }
  const std::string& text() const { return text_; }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

// Counts bytes and lines and keeps nothing (benchmarks: the log is produced but not stored).
class CountingLogSink final : public LogSink {
 public:
  void write_line(std::string_view line) override {
    bytes_ += line.size() + 1;
    ++lines_;
  }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t lines() const { return lines_; }

 private:
  std::uint64_t bytes_ = 0;
  std::uint64_t lines_ = 0;
};

// Formats records as JSON lines into a sink. Reuses one buffer: writing a state record
// allocates nothing once the buffer has grown.
class LogWriter {
 public:
  explicit LogWriter(LogSink& sink) : sink_(&sink) {}

  // The header's `configuration_json` must be one JSON object (a match writes its MatchConfig
  // there, see match_config_json in match_config.h); it is embedded as given.
  void write_header(const LogHeader& header);
  void write_state(const LogState& state);
  void write_event(const LogEvent& event);
  void write_end(const LogEnd& end);

 private:
  LogSink* sink_;
  std::string buffer_;
};

// Reads a log back. Returns nullopt with `error` ("line 3: ...") on a line that is not JSON, a
// first line that is not a version-1 header, or a record of unknown type or shape. A log cut
// off before its end record reads fine, with `end` empty.
std::optional<MatchLog> read_match_log(std::string_view text, std::string& error);

// FNV-1a 64 of `text`, as 16 lower-case hex digits: the header's IR hash of a playbook's
// ir::to_json_text.
std::string fnv1a64_hex(std::string_view text);

}  // namespace huddle::sim::match
