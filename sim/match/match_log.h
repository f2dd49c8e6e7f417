// The match log: JSON Lines, one record per line, versioned (docs/log.md is the contract). What
// a match writes and what its metrics are computed from. Its state and event lines are the
// match's records (records.h); this header adds the header and end records and the
// writer/reader API. The JSON itself lives in record_json.cpp (nlohmann-json stays there).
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
#include <vector>

#include "sim/match/records.h"

namespace huddle::sim::match {

// Bump on any change of a record's meaning or shape, and say what changed in docs/log.md. A key
// added to a record stays within the version (readers skip keys they do not know), and the
// reader accepts the record without it: docs/log.md lists those.
inline constexpr int kLogVersion = 3;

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

struct LogEnd {
  double time = 0;  // s, match time at the end
  std::array<int, 2> score = {0, 0};
  std::int64_t ticks = 0;                // match ticks run
  std::int64_t physics_steps = 0;        // of those, ticks in which physics stepped (ball in play)
  bool finished = false;                 // the match reached full time (false: stopped early)
  std::array<NetworkRecord, 2> network;  // per team, at the end
};

// A whole log read back.
struct MatchLog {
  LogHeader header;
  std::vector<StateRecord> states;
  std::vector<EventRecord> events;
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

// Where a match's records go, in the order the match makes them: its log's writer (LogWriter,
// JSON lines) or a recorder that keeps them typed (MatchRecorder).
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void write_header(const LogHeader& header) = 0;
  virtual void write_state(const StateRecord& state) = 0;
  virtual void write_event(const EventRecord& event) = 0;
  virtual void write_end(const LogEnd& end) = 0;
};

// Formats records as JSON lines into a sink. Reuses one buffer: writing a state record
// allocates nothing once the buffer has grown.
class LogWriter final : public RecordSink {
 public:
  explicit LogWriter(LogSink& sink) : sink_(&sink) {}

  // The header's `configuration_json` must be one JSON object (a match writes its MatchConfig
  // there, see match_config_json in match_config.h); it is embedded as given.
  void write_header(const LogHeader& header) override;
  void write_state(const StateRecord& state) override;
  void write_event(const EventRecord& event) override;
  void write_end(const LogEnd& end) override;

 private:
  LogSink* sink_;
  std::string buffer_;
};

// Keeps a match's records typed, as a MatchLog: what read_match_log gives of the match's log,
// without the text in between (an experiment's trials compute their metrics from it). The values
// are the match's own, not rounded as the log writes them (records.h), so metrics computed from
// it may differ from the log's in their last digits; and the header's configuration_json is the
// match's, as written, not re-serialised.
class MatchRecorder final : public RecordSink {
 public:
  void write_header(const LogHeader& header) override { log_.header = header; }
  void write_state(const StateRecord& state) override { log_.states.push_back(state); }
  void write_event(const EventRecord& event) override { log_.events.push_back(event); }
  void write_end(const LogEnd& end) override { log_.end = end; }
  const MatchLog& log() const { return log_; }

 private:
  MatchLog log_;
};

// Reads a log back. Returns nullopt with `error` ("line 3: ...") on a line that is not JSON, a
// first line that is not a version-2 header, or a record of unknown type or shape. A log cut
// off before its end record reads fine, with `end` empty.
std::optional<MatchLog> read_match_log(std::string_view text, std::string& error);

// Text from outside the match (a coach's play name) as the log records it: `text` when it has
// at most `limit` bytes; else its first bytes up to `limit`, cut at a UTF-8 character boundary,
// then "…" and the original length ("Pressur… (61440 bytes)"). A name must not fill the log.
inline constexpr std::size_t kClipBytes = 64;
std::string clip_text(std::string_view text, std::size_t limit = kClipBytes);

// FNV-1a 64 of `text`, as 16 lower-case hex digits: the header's IR hash of a playbook's
// ir::to_json_text.
std::string fnv1a64_hex(std::string_view text);

}  // namespace huddle::sim::match
