// The match log's JSON (docs/log.md). Writing is a small hand-rolled formatter: a full match
// writes some 12 000 state records, and building a nlohmann tree for each would cost more than
// the rest of the log machinery together; keys come out in a fixed order and numbers through
// std::to_chars, so the bytes depend on nothing but the values. Reading uses nlohmann-json
// (ordered, so an event's fields keep the order they were written in).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "compiler/ir/names.h"
#include "sim/match/match_config.h"
#include "sim/match/match_log.h"

namespace huddle::sim::match {

namespace {

// Decimal places of the rounded quantities (match_log.h): 0.1 mm, 0.1 mrad, 1 µs.
constexpr int kPositionDecimals = 4;
constexpr int kAngleDecimals = 4;
constexpr int kTimeDecimals = 6;

// Appends JSON to a string. Commas are placed by the nesting level's `first` flag; a key
// suppresses the comma of the value that follows it. It writes through a cursor into the
// string, grown ahead (a state record is some 1.4 kB of small pieces, and push_back/append's
// bookkeeping per piece cost as much as the formatting). The string's bytes past the cursor are
// room, not text: finish() trims the string to what was written, and must be called before the
// string is read; a line buffer that is overwritten line after line (overwrite()) is read
// through written() instead and keeps its size, so that its room is not zeroed for every line.
class JsonOut {
 public:
  explicit JsonOut(std::string& out) : JsonOut(out, out.size()) {}
  static JsonOut overwrite(std::string& buffer) { return JsonOut(buffer, 0); }
  JsonOut(const JsonOut&) = delete;
  JsonOut& operator=(const JsonOut&) = delete;

  std::string& finish() {
    out_.resize(static_cast<std::size_t>(p_ - out_.data()));
    p_ = end_ = nullptr;
    return out_;
  }
  std::string_view written() const {
    return std::string_view(out_.data(), static_cast<std::size_t>(p_ - out_.data()));
  }

  JsonOut& begin_object() { return open('{'); }
  JsonOut& end_object() { return close('}'); }
  JsonOut& begin_array() { return open('['); }
  JsonOut& end_array() { return close(']'); }

  JsonOut& key(std::string_view name) {
    comma();
    quoted(name);
    put(':');
    after_key_ = true;
    return *this;
  }
  // A key written in this file: an identifier, nothing to escape, its length known here.
  template <std::size_t N>
  JsonOut& key(const char (&name)[N]) {
    comma();
    constexpr std::size_t n = N - 1;
    if (static_cast<std::size_t>(end_ - p_) < n + 3) grow(n + 3);
    *p_++ = '"';
    std::memcpy(p_, name, n);
    p_ += n;
    *p_++ = '"';
    *p_++ = ':';
    after_key_ = true;
    return *this;
  }

  JsonOut& null() {
    comma();
    put("null");
    return *this;
  }
  JsonOut& boolean(bool value) {
    comma();
    put(value ? "true" : "false");
    return *this;
  }
  JsonOut& integer(std::int64_t value) {
    comma();
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  JsonOut& unsigned_integer(std::uint64_t value) {
    comma();
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  // The shortest text that reads back as the same double; null for a non-finite value.
  JsonOut& number(double value) {
    comma();
    if (!std::isfinite(value)) {
      put("null");
      return *this;
    }
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }
  // Rounded to `decimals` places (0..6; halves away from zero), trailing zeros dropped, never
  // "-0". Formatted from the rounded integer: a state record holds some 60 such numbers, and
  // this is several times faster than to_chars' fixed format.
  JsonOut& fixed(double value, int decimals) {
    comma();
    if (!std::isfinite(value)) {
      put("null");
      return *this;
    }
    static constexpr std::int64_t kPowers[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
    const std::int64_t unit = kPowers[decimals];
    const double scaled = value * static_cast<double>(unit);
    if (!(std::abs(scaled) < 9.0e15)) return number_unchecked(value);  // beyond exact integers
    std::int64_t n = std::llround(scaled);
    if (n < 0) {
      put('-');
      n = -n;
    } else if (n == 0) {
      put('0');
      return *this;
    }
    char buffer[24];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, n / unit);
    put(buffer, result.ptr);
    std::int64_t fraction = n % unit;
    if (fraction != 0) {
      int digits = decimals;
      while (fraction % 10 == 0) {
        fraction /= 10;
        --digits;
      }
      char text[8];
      for (int i = digits - 1; i >= 0; --i) {
        text[i] = static_cast<char>('0' + fraction % 10);
        fraction /= 10;
      }
      put('.');
      put(text, static_cast<std::size_t>(digits));
    }
    return *this;
  }
  JsonOut& string(std::string_view value) {
    comma();
    quoted(value);
    return *this;
  }
  // A value already formatted as JSON (the header's configuration object).
  JsonOut& raw(std::string_view json) {
    comma();
    put(json);
    return *this;
  }

  JsonOut& time(double seconds) { return fixed(seconds, kTimeDecimals); }
  JsonOut& position(double metres) { return fixed(metres, kPositionDecimals); }
  JsonOut& point(double x, double y) {
    begin_array();
    position(x);
    position(y);
    return end_array();
  }
  JsonOut& pose(const LogPose& p) {
    begin_array();
    position(p.x);
    position(p.y);
    fixed(p.heading, kAngleDecimals);
    return end_array();
  }

 private:
  // Writes from byte `from` of `out` on.
  JsonOut(std::string& out, std::size_t from) : out_(out) {
    if (out_.size() < from + kInitialRoom) out_.resize(from + kInitialRoom);
    p_ = out_.data() + from;
    end_ = out_.data() + out_.size();
  }

  JsonOut& open(char bracket) {
    comma();
    put(bracket);
    first_[++depth_] = true;
    return *this;
  }
  JsonOut& close(char bracket) {
    put(bracket);
    --depth_;
    return *this;
  }
  JsonOut& number_unchecked(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    put(buffer, result.ptr);
    return *this;
  }

  void comma() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (depth_ > 0) {
      if (!first_[depth_]) put(',');
      first_[depth_] = false;
    }
  }

  static bool plain(std::string_view text) {
    for (char c : text) {
      if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) return false;
    }
    return true;
  }

  void quoted(std::string_view text) {
    put('"');
    if (plain(text)) {  // names and keys: nothing to escape
      put(text);
      put('"');
      return;
    }
    for (char c : text) {
      const auto u = static_cast<unsigned char>(c);
      switch (c) {
        case '"':
          put("\\\"");
          break;
        case '\\':
          put("\\\\");
          break;
        case '\n':
          put("\\n");
          break;
        case '\r':
          put("\\r");
          break;
        case '\t':
          put("\\t");
          break;
        default:
          if (u < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
            put(escaped);
          } else {
            put(c);  // UTF-8 passes through as it is
          }
      }
    }
    put('"');
  }

  [[gnu::always_inline]] void put(char c) {
    if (p_ == end_) grow(1);
    *p_++ = c;
  }
  [[gnu::always_inline]] void put(const char* text, std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) grow(n);
    std::memcpy(p_, text, n);
    p_ += n;
  }
  void put(const char* first, const char* last) {
    put(first, static_cast<std::size_t>(last - first));
  }
  void put(std::string_view text) { put(text.data(), text.size()); }
  [[gnu::noinline]] void grow(std::size_t n) {
    const auto used = static_cast<std::size_t>(p_ - out_.data());
    out_.resize(std::max(2 * out_.size(), used + n));
    p_ = out_.data() + used;
    end_ = out_.data() + out_.size();
  }

  static constexpr std::size_t kInitialRoom = 4096;  // a state record and then some
  std::string& out_;
  char* p_ = nullptr;  // the next byte to write
  char* end_ = nullptr;
  static constexpr int kMaxDepth = 16;  // our records nest four deep at most
  bool first_[kMaxDepth + 1] = {};
  int depth_ = 0;
  bool after_key_ = false;
};

void write_value(JsonOut& out, const LogValue& value) {
  struct Visitor {
    JsonOut& out;
    void operator()(std::monostate) const { out.null(); }
    void operator()(bool b) const { out.boolean(b); }
    void operator()(std::int64_t i) const { out.integer(i); }
    // Event numbers are times (s) and positions (m): rounded like the state's times.
    void operator()(double d) const { out.fixed(d, kTimeDecimals); }
    void operator()(const std::string& s) const { out.string(s); }
    void operator()(const std::vector<double>& list) const {
      out.begin_array();
      for (double d : list) out.fixed(d, kPositionDecimals);
      out.end_array();
    }
  };
  std::visit(Visitor{out}, value);
}

void write_network(JsonOut& out, const net::NetworkConfig& n) {
  out.begin_object();
  out.key("latency").number(n.latency);
  out.key("jitter").number(n.jitter);
  out.key("loss").number(n.loss);
  out.key("rate_cap").number(n.rate_cap);
  out.key("rate_burst").number(n.rate_burst);
  out.key("max_in_flight").unsigned_integer(n.max_in_flight);
  out.key("outages").begin_array();
  for (const net::Outage& o : n.outages) {
    out.begin_object();
    out.key("team").integer(o.team);
    out.key("start").number(o.start);
    out.key("end").number(o.end);
    out.key("robots").begin_array();
    for (int robot : o.robots) out.integer(robot);
    out.end_array();
    out.end_object();
  }
  out.end_array();
  out.end_object();
}

// --- reading ---------------------------------------------------------------------------------

using Json = nlohmann::ordered_json;

// A shape error in a record: caught per line and reported with its line number.
struct ShapeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const Json& member(const Json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) throw ShapeError(std::string("missing `") + key + "`");
  return *it;
}

double as_number(const Json& value, const char* what) {
  if (!value.is_number()) throw ShapeError(std::string("`") + what + "` must be a number");
  return value.get<double>();
}

std::int64_t as_integer(const Json& value, const char* what) {
  if (!value.is_number_integer()) {
    throw ShapeError(std::string("`") + what + "` must be an integer");
  }
  return value.get<std::int64_t>();
}

int as_int(const Json& value, const char* what) {
  return static_cast<int>(as_integer(value, what));
}

std::string as_string(const Json& value, const char* what) {
  if (!value.is_string()) throw ShapeError(std::string("`") + what + "` must be a string");
  return value.get<std::string>();
}

bool as_bool(const Json& value, const char* what) {
  if (!value.is_boolean()) throw ShapeError(std::string("`") + what + "` must be true or false");
  return value.get<bool>();
}

std::array<int, 2> as_score(const Json& value) {
  if (!value.is_array() || value.size() != 2) throw ShapeError("`score` must be [home, away]");
  return {as_int(value[0], "score"), as_int(value[1], "score")};
}

LogPoint as_point(const Json& value, const char* what) {
  if (!value.is_array() || value.size() != 2) {
    throw ShapeError(std::string("`") + what + "` must be [x, y]");
  }
  return {as_number(value[0], what), as_number(value[1], what)};
}

LogPose as_pose(const Json& value, const char* what) {
  if (!value.is_array() || value.size() != 3) {
    throw ShapeError(std::string("`") + what + "` must be [x, y, heading]");
  }
  return {as_number(value[0], what), as_number(value[1], what), as_number(value[2], what)};
}

std::vector<std::string> as_names(const Json& value, const char* what) {
  if (!value.is_array()) throw ShapeError(std::string("`") + what + "` must be a list of names");
  std::vector<std::string> names;
  for (const Json& item : value) names.push_back(as_string(item, what));
  return names;
}

// The header's `regions` of a team: one {x0, y0, x1, y1} per role.
std::vector<LogRegion> as_regions(const Json& value, std::size_t roles) {
  if (!value.is_array() || value.size() != roles) {
    throw ShapeError("`regions` must list one region per role");
  }
  std::vector<LogRegion> regions;
  regions.reserve(value.size());
  for (const Json& r : value) {
    if (!r.is_object()) throw ShapeError("a region must be {x0, y0, x1, y1}");
    regions.push_back({as_number(member(r, "x0"), "x0"), as_number(member(r, "y0"), "y0"),
                       as_number(member(r, "x1"), "x1"), as_number(member(r, "y1"), "y1")});
  }
  return regions;
}

LogValue as_value(const Json& value, const std::string& key) {
  if (value.is_null()) return std::monostate{};
  if (value.is_boolean()) return value.get<bool>();
  if (value.is_number_integer()) return value.get<std::int64_t>();
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::vector<double> list;
    for (const Json& item : value) list.push_back(as_number(item, key.c_str()));
    return list;
  }
  throw ShapeError("`" + key + "` must be null, true, false, a number, a string or a list");
}

LogHeader read_header(const Json& j) {
  LogHeader h;
  h.log_version = as_int(member(j, "log_version"), "log_version");
  if (h.log_version != kLogVersion) {
    throw ShapeError("log_version " + std::to_string(h.log_version) + " is not supported (this " +
                     "reader reads version " + std::to_string(kLogVersion) + ")");
  }
  const Json& seed = member(j, "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
    throw ShapeError("`seed` must be a non-negative integer");
  }
  h.seed = seed.get<std::uint64_t>();
  h.profile = as_string(member(j, "profile"), "profile");
  h.team_size = as_int(member(j, "team_size"), "team_size");
  h.half_seconds = as_number(member(j, "half_seconds"), "half_seconds");
  h.step_seconds = as_number(member(j, "step_seconds"), "step_seconds");
  h.state_rate = as_number(member(j, "state_rate"), "state_rate");
  const Json& teams = member(j, "teams");
  if (!teams.is_array() || teams.size() != 2) throw ShapeError("`teams` must list two teams");
  for (std::size_t t = 0; t < 2; ++t) {
    const Json& team = teams[t];
    LogTeam& out = h.teams[t];
    out.team = as_int(member(team, "team"), "team");
    out.name = as_string(member(team, "name"), "name");
    out.ir_hash = as_string(member(team, "ir_hash"), "ir_hash");
    out.scheme = as_string(member(team, "scheme"), "scheme");
    out.team_size = as_int(member(team, "team_size"), "team_size");
    out.default_play = as_string(member(team, "default_play"), "default_play");
    out.plays = as_names(member(team, "plays"), "plays");
    out.roles = as_names(member(team, "roles"), "roles");
    // Optional: logs written before the header carried the regions have none.
    if (const auto regions = team.find("regions"); regions != team.end()) {
      out.regions = as_regions(*regions, out.roles.size());
    }
  }
  const Json& configuration = member(j, "configuration");
  if (!configuration.is_object()) throw ShapeError("`configuration` must be an object");
  h.configuration_json = configuration.dump();
  return h;
}

LogState read_state(const Json& j) {
  LogState s;
  s.time = as_number(member(j, "t"), "t");
  s.phase = as_string(member(j, "phase"), "phase");
  s.half = as_int(member(j, "half"), "half");
  s.half_time_left = as_number(member(j, "half_left"), "half_left");
  s.game_time_left = as_number(member(j, "game_left"), "game_left");
  s.score = as_score(member(j, "score"));
  s.ball = as_point(member(j, "ball"), "ball");
  const Json& robots = member(j, "robots");
  if (!robots.is_array()) throw ShapeError("`robots` must be a list");
  s.robots.reserve(robots.size());
  for (const Json& r : robots) {
    LogRobot robot;
    robot.team = as_int(member(r, "team"), "team");
    robot.number = as_int(member(r, "number"), "number");
    robot.active = as_bool(member(r, "active"), "active");
    robot.pose = as_pose(member(r, "pose"), "pose");
    robot.belief = as_pose(member(r, "belief"), "belief");
    const Json& ball = member(r, "ball_belief");
    if (!ball.is_null()) robot.ball_belief = as_point(ball, "ball_belief");
    robot.play = as_string(member(r, "play"), "play");
    robot.role = as_string(member(r, "role"), "role");
    robot.action = as_string(member(r, "action"), "action");
    robot.fallback = as_bool(member(r, "fallback"), "fallback");
    robot.leader = as_int(member(r, "leader"), "leader");
    s.robots.push_back(std::move(robot));
  }
  return s;
}

LogEvent read_event(const Json& j) {
  LogEvent e;
  e.time = as_number(member(j, "t"), "t");
  e.kind = as_string(member(j, "event"), "event");
  for (const auto& [key, value] : j.items()) {
    if (key == "type" || key == "t" || key == "event") continue;
    e.fields.push_back(LogField{key, as_value(value, key)});
  }
  return e;
}

LogEnd read_end(const Json& j) {
  LogEnd end;
  end.time = as_number(member(j, "t"), "t");
  end.score = as_score(member(j, "score"));
  end.ticks = as_integer(member(j, "ticks"), "ticks");
  end.physics_steps = as_integer(member(j, "physics_steps"), "physics_steps");
  end.finished = as_bool(member(j, "finished"), "finished");
  const Json& network = member(j, "network");
  if (!network.is_array() || network.size() != 2) {
    throw ShapeError("`network` must list two teams");
  }
  for (std::size_t t = 0; t < 2; ++t) {
    const Json& n = network[t];
    LogNetwork& out = end.network[t];
    out.sent = as_integer(member(n, "sent"), "sent");
    out.rate_capped = as_integer(member(n, "rate_capped"), "rate_capped");
    out.delivered = as_integer(member(n, "delivered"), "delivered");
    out.lost = as_integer(member(n, "lost"), "lost");
    out.blacked_out = as_integer(member(n, "blacked_out"), "blacked_out");
    out.overflowed = as_integer(member(n, "overflowed"), "overflowed");
    out.mean_latency = as_number(member(n, "mean_latency"), "mean_latency");
  }
  return end;
}

}  // namespace

// --- writing ---------------------------------------------------------------------------------

void LogWriter::write_header(const LogHeader& h) {
  JsonOut out = JsonOut::overwrite(buffer_);
  out.begin_object();
  out.key("type").string("header");
  out.key("log_version").integer(h.log_version);
  out.key("seed").unsigned_integer(h.seed);
  out.key("profile").string(h.profile);
  out.key("team_size").integer(h.team_size);
  out.key("half_seconds").number(h.half_seconds);
  out.key("step_seconds").number(h.step_seconds);
  out.key("state_rate").number(h.state_rate);
  out.key("teams").begin_array();
  for (const LogTeam& t : h.teams) {
    out.begin_object();
    out.key("team").integer(t.team);
    out.key("side").string(t.team == 0 ? "home" : "away");
    out.key("name").string(t.name);
    out.key("ir_hash").string(t.ir_hash);
    out.key("scheme").string(t.scheme);
    out.key("team_size").integer(t.team_size);
    out.key("default_play").string(t.default_play);
    out.key("plays").begin_array();
    for (const std::string& play : t.plays) out.string(play);
    out.end_array();
    out.key("roles").begin_array();
    for (const std::string& role : t.roles) out.string(role);
    out.end_array();
    // Added within version 1 (docs/log.md): a header without it still reads, and a team given
    // none (a header built by hand) is written without it, as it reads back.
    if (!t.regions.empty()) {
      out.key("regions").begin_array();
      for (const LogRegion& r : t.regions) {
        out.begin_object();
        out.key("x0").number(r.x0);
        out.key("y0").number(r.y0);
        out.key("x1").number(r.x1);
        out.key("y1").number(r.y1);
        out.end_object();
      }
      out.end_array();
    }
    out.end_object();
  }
  out.end_array();
  out.key("configuration").raw(h.configuration_json.empty() ? "{}" : h.configuration_json);
  out.end_object();
  sink_->write_line(out.written());
}

void LogWriter::write_state(const LogState& s) {
  JsonOut out = JsonOut::overwrite(buffer_);
  out.begin_object();
  out.key("type").string("state");
  out.key("t").time(s.time);
  out.key("phase").string(s.phase);
  out.key("half").integer(s.half);
  out.key("half_left").time(s.half_time_left);
  out.key("game_left").time(s.game_time_left);
  out.key("score").begin_array().integer(s.score[0]).integer(s.score[1]).end_array();
  out.key("ball").point(s.ball.x, s.ball.y);
  out.key("robots").begin_array();
  for (const LogRobot& r : s.robots) {
    out.begin_object();
    out.key("team").integer(r.team);
    out.key("number").integer(r.number);
    out.key("active").boolean(r.active);
    out.key("pose").pose(r.pose);
    out.key("belief").pose(r.belief);
    out.key("ball_belief");
    if (r.ball_belief) {
      out.point(r.ball_belief->x, r.ball_belief->y);
    } else {
      out.null();
    }
    out.key("play").string(r.play);
    out.key("role").string(r.role);
    out.key("action").string(r.action);
    out.key("fallback").boolean(r.fallback);
    out.key("leader").integer(r.leader);
    out.end_object();
  }
  out.end_array();
  out.end_object();
  sink_->write_line(out.written());
}

void LogWriter::write_event(const LogEvent& e) {
  JsonOut out = JsonOut::overwrite(buffer_);
  out.begin_object();
  out.key("type").string("event");
  out.key("t").time(e.time);
  out.key("event").string(e.kind);
  for (const LogField& field : e.fields) {
    out.key(field.key);
    write_value(out, field.value);
  }
  out.end_object();
  sink_->write_line(out.written());
}

void LogWriter::write_end(const LogEnd& e) {
  JsonOut out = JsonOut::overwrite(buffer_);
  out.begin_object();
  out.key("type").string("end");
  out.key("t").time(e.time);
  out.key("score").begin_array().integer(e.score[0]).integer(e.score[1]).end_array();
  out.key("ticks").integer(e.ticks);
  out.key("physics_steps").integer(e.physics_steps);
  out.key("finished").boolean(e.finished);
  out.key("network").begin_array();
  for (std::size_t t = 0; t < e.network.size(); ++t) {
    const LogNetwork& n = e.network[t];
    out.begin_object();
    out.key("team").integer(static_cast<std::int64_t>(t));
    out.key("sent").integer(n.sent);
    out.key("rate_capped").integer(n.rate_capped);
    out.key("delivered").integer(n.delivered);
    out.key("lost").integer(n.lost);
    out.key("blacked_out").integer(n.blacked_out);
    out.key("overflowed").integer(n.overflowed);
    out.key("mean_latency").time(n.mean_latency);
    out.end_object();
  }
  out.end_array();
  out.end_object();
  sink_->write_line(out.written());
}

std::string match_config_json(const MatchConfig& c) {
  std::string text;
  JsonOut out(text);
  out.begin_object();
  out.key("profile").string(c.profile);
  out.key("seed").unsigned_integer(c.seed);
  out.key("half_seconds");
  if (c.half_seconds) {
    out.number(*c.half_seconds);
  } else {
    out.null();
  }
  out.key("state_rate").number(c.state_rate);
  out.key("teams").begin_array();
  for (const TeamSetup& team : c.teams) {
    out.begin_object();
    out.key("playbook").string(team.playbook ? team.playbook->source : "");
    out.key("scheme_override");
    if (team.scheme) {
      out.string(ir::name(*team.scheme));
    } else {
      out.null();
    }
    out.end_object();
  }
  out.end_array();
  out.key("network").begin_array();
  for (const net::NetworkConfig& n : c.network) write_network(out, n);
  out.end_array();
  const perception::CameraModel camera = c.camera ? *c.camera : profile_camera(c.profile);
  out.key("camera").begin_object();
  out.key("field_of_view").number(camera.field_of_view);
  out.key("range").number(camera.range);
  out.key("range_noise").number(camera.range_noise);
  out.key("bearing_noise").number(camera.bearing_noise);
  out.key("miss_probability").number(camera.miss_probability);
  out.key("identifies_numbers").boolean(camera.identifies_numbers);
  out.key("self_position_noise").number(camera.self_position_noise);
  out.key("self_heading_noise").number(camera.self_heading_noise);
  out.end_object();
  const referee::RefereeConfig& r = c.referee;
  out.key("referee").begin_object();
  out.key("first_kickoff_team").integer(r.first_kickoff_team);
  out.key("kickoff_seconds").number(r.kickoff_seconds);
  out.key("goal_pause_seconds").number(r.goal_pause_seconds);
  out.key("halftime_seconds").number(r.halftime_seconds);
  out.key("timeout_max_seconds").number(r.timeout_max_seconds);
  out.key("keep_away_seconds").number(r.keep_away_seconds);
  out.key("stall_seconds").number(r.stall_seconds);
  out.key("stall_radius").number(r.stall_radius);
  out.key("penalty_seconds").number(r.penalty_seconds);
  out.key("illegal_defender_seconds").number(r.illegal_defender_seconds);
  out.key("random_penalty_rate").number(r.random_penalty_rate);
  out.key("random_crash_rate").number(r.random_crash_rate);
  out.end_object();
  out.key("faults").begin_object();
  out.key("robot_faults").begin_array();
  for (const referee::RobotFault& f : c.faults.robot_faults) {
    out.begin_object();
    out.key("team").integer(f.robot.team);
    out.key("number").integer(f.robot.number);
    out.key("at").number(f.at);
    out.key("duration").number(f.duration);
    out.key("for_good").boolean(f.for_good);
    out.end_object();
  }
  out.end_array();
  out.key("network_outages").begin_array();
  for (const referee::NetworkOutage& o : c.faults.network_outages) {
    out.begin_object();
    out.key("team").integer(o.team);
    out.key("start").number(o.start);
    out.key("end").number(o.end);
    out.key("robots").begin_array();
    for (int robot : o.robots) out.integer(robot);
    out.end_array();
    out.end_object();
  }
  out.end_array();
  out.key("leader_crashes").begin_array();
  for (const referee::LeaderCrash& l : c.faults.leader_crashes) {
    out.begin_object();
    out.key("team").integer(l.team);
    out.key("at").number(l.at);
    out.end_object();
  }
  out.end_array();
  out.end_object();
  out.end_object();
  out.finish();
  return text;
}

// --- reading ---------------------------------------------------------------------------------

std::optional<MatchLog> read_match_log(std::string_view text, std::string& error) {
  MatchLog log;
  std::size_t line_number = 0;
  std::size_t position = 0;
  bool have_header = false;
  while (position < text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    if (line.empty()) continue;
    const auto fail = [&](const std::string& what) {
      error = "line " + std::to_string(line_number) + ": " + what;
      return std::nullopt;
    };
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return fail("not valid JSON");
    if (!j.is_object()) return fail("a record must be a JSON object");
    if (log.end) return fail("a record after the end record");
    try {
      const std::string type = as_string(member(j, "type"), "type");
      if (!have_header) {
        if (type != "header") return fail("the first record must be the header");
        log.header = read_header(j);
        have_header = true;
      } else if (type == "state") {
        log.states.push_back(read_state(j));
      } else if (type == "event") {
        log.events.push_back(read_event(j));
      } else if (type == "end") {
        log.end = read_end(j);
      } else if (type == "header") {
        return fail("a second header");
      } else {
        return fail("unknown record type `" + type + "`");
      }
    } catch (const ShapeError& e) {
      return fail(e.what());
    } catch (const nlohmann::json::exception& e) {
      return fail(e.what());
    }
  }
  if (!have_header) {
    error = "empty log: no header";
    return std::nullopt;
  }
  return log;
}

}  // namespace huddle::sim::match
