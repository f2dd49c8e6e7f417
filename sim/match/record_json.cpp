// The one codec of the match's records (records.h) and of the rest of its log (docs/log.md):
// the state and event records go to the log and to the WebSocket through write_members() and
// write_record(); the header, the end record and the configuration are the log's alone. Writing
// goes through JsonWriter (json_writer.h): keys in a fixed order, numbers through std::to_chars.
// Reading uses nlohmann-json. A record's members are walked by its own fields() list, by
// FieldWriter to write it and by FieldReader to read it back: how each type of member is written
// is decided here, once.
#include "sim/match/record_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "ir/names.h"
#include "sim/match/match_config.h"
#include "sim/match/match_log.h"
#include "sim/match/record_names.h"

namespace huddle::sim::match {

namespace {

void write_outage(JsonWriter& out, const net::Outage& o) {
  out.begin_object();
  out.key("team").integer(o.team);
  out.key("start").number(o.start);
  out.key("end").number(o.end);
  out.key("robots").begin_array();
  for (int robot : o.robots) out.integer(robot);
  out.end_array();
  out.end_object();
}

// A trial's set-up (docs/log.md, the header's `configuration.trial`).
void write_trial(JsonWriter& out, const TrialSetup& t) {
  out.begin_object();
  out.key("opponents").boolean(t.opponents);
  out.key("start").begin_array();
  for (const StartPose& s : t.start) {
    out.begin_object();
    out.key("number").integer(s.number);
    out.key("pose").begin_array();
    out.number(s.pose.position.x()).number(s.pose.position.y()).number(s.pose.heading);
    out.end_array();
    out.end_object();
  }
  out.end_array();
  out.key("ball");
  if (t.ball) {
    out.begin_array().number(t.ball->x()).number(t.ball->y()).end_array();
  } else {
    out.null();
  }
  out.key("ball_velocity").begin_array();
  out.number(t.ball_velocity.x()).number(t.ball_velocity.y()).end_array();
  out.key("end_on_goal").boolean(t.end_on_goal);
  out.key("end_on_back_line").boolean(t.end_on_back_line);
  out.key("end_on_post").boolean(t.end_on_post);
  out.key("time_limit").number(t.time_limit);
  out.end_object();
}

// One action of the coach schedule, in the shape of the coach event it makes.
void write_scheduled(JsonWriter& out, const ScheduledCoachAction& a) {
  out.begin_object();
  out.key("at").number(a.at);
  out.key("team").integer(a.team);
  switch (a.kind) {
    case ScheduledCoachAction::Kind::ForcePlay:
      out.key("action").string(name(CoachAction::ForcePlay));
      out.key("play").string(a.play);
      out.key("hold").number(a.hold_seconds);  // null: until another forced play
      break;
    case ScheduledCoachAction::Kind::SetWeights:
      out.key("action").string(name(CoachAction::SetWeights));
      out.key("weights").begin_array();
      for (const PlayWeight& w : a.weights) {
        out.begin_object();
        out.key("play").string(w.play);
        out.key("weight").number(w.weight);
        out.end_object();
      }
      out.end_array();
      break;
  }
  out.end_object();
}

void write_network(JsonWriter& out, const net::NetworkConfig& n) {
  out.begin_object();
  out.key("latency").number(n.latency);
  out.key("jitter").number(n.jitter);
  out.key("loss").number(n.loss);
  out.key("rate_cap").number(n.rate_cap);
  out.key("rate_burst").number(n.rate_burst);
  out.key("max_in_flight").unsigned_integer(n.max_in_flight);
  out.key("outages").begin_array();
  for (const net::Outage& o : n.outages) write_outage(out, o);
  out.end_array();
  out.end_object();
}

// Writes a record's members, walking its fields() list (records.h's conventions).
class FieldWriter {
 public:
  explicit FieldWriter(JsonWriter& out) : out_(out) {}

  template <std::size_t N, class T>
  void operator()(const char (&key)[N], const T& value) {
    out_.key(key);
    write(value);
  }

 private:
  void write(bool value) { out_.boolean(value); }
  void write(int value) { out_.integer(value); }
  void write(std::int64_t value) { out_.integer(value); }
  void write(double seconds) { out_.time(seconds); }
  void write(const std::string& name) {  // "" is none
    if (name.empty()) {
      out_.null();
    } else {
      out_.string(name);
    }
  }
  void write(const Point& p) { out_.point(p.x, p.y); }
  void write(const Pose& p) { out_.pose(p.x, p.y, p.heading); }
  void write(const std::vector<double>& values) {  // weights: to 4 decimals, as positions
    out_.begin_array();
    for (double v : values) out_.position(v);
    out_.end_array();
  }
  template <class T>
  void write(const std::optional<T>& value) {
    if (value) {
      write(*value);
    } else {
      out_.null();
    }
  }
  template <class T>
  void write(const std::vector<T>& items) {
    out_.begin_array();
    for (const T& item : items) write(item);
    out_.end_array();
  }
  template <class T, std::size_t N>
  void write(const std::array<T, N>& items) {
    out_.begin_array();
    for (const T& item : items) write(item);
    out_.end_array();
  }
  template <class Enum>
  requires std::is_enum_v<Enum>
  void write(const Enum& value) { out_.string(name(value)); }
  template <class Record>  // a nested record: an object of its fields
  void write(const Record& record) {
    out_.begin_object();
    Record::fields(record, *this);
    out_.end_object();
  }

  JsonWriter& out_;
};

// --- reading ---------------------------------------------------------------------------------

using Json = nlohmann::ordered_json;

// Keys added to a record within the log's version, which a log written before them lacks.
bool added_within_version(std::string_view key) {
  return key == "adaptation";  // the team state's, with ADAPT
}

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

// Reads a record's members back, walking the same fields() list: every key is required but the
// ones added within the log's version (docs/log.md lists them), and keys the list does not name
// are skipped.
class FieldReader {
 public:
  explicit FieldReader(const Json& object) : object_(object) {}

  template <class T>
  void operator()(const char* key, T& value) {
    if (added_within_version(key) && !object_.contains(key)) {
      value = T{};
      return;
    }
    read(member(object_, key), key, value);
  }

 private:
  static void read(const Json& j, const char* key, bool& out) { out = as_bool(j, key); }
  static void read(const Json& j, const char* key, int& out) { out = as_int(j, key); }
  static void read(const Json& j, const char* key, std::int64_t& out) { out = as_integer(j, key); }
  static void read(const Json& j, const char* key, double& out) { out = as_number(j, key); }
  static void read(const Json& j, const char* key, std::string& out) {
    out = j.is_null() ? std::string() : as_string(j, key);
  }
  static void read(const Json& j, const char* key, Point& out) {
    if (!j.is_array() || j.size() != 2) {
      throw ShapeError(std::string("`") + key + "` must be [x, y]");
    }
    out = {as_number(j[0], key), as_number(j[1], key)};
  }
  static void read(const Json& j, const char* key, Pose& out) {
    if (!j.is_array() || j.size() != 3) {
      throw ShapeError(std::string("`") + key + "` must be [x, y, heading]");
    }
    out = {as_number(j[0], key), as_number(j[1], key), as_number(j[2], key)};
  }
  template <class T>
  static void read(const Json& j, const char* key, std::optional<T>& out) {
    if (j.is_null()) {
      out.reset();
      return;
    }
    read(j, key, out.emplace());
  }
  // A list of numbers (a coach's weights): null is a number that was not finite (the writer's
  // null), read as NaN, so that a refused call's log reads back.
  static void read(const Json& j, const char* key, std::vector<double>& out) {
    if (!j.is_array()) throw ShapeError(std::string("`") + key + "` must be a list of numbers");
    out.clear();
    for (const Json& item : j) {
      out.push_back(item.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                   : as_number(item, key));
    }
  }
  template <class T>
  static void read(const Json& j, const char* key, std::vector<T>& out) {
    if (!j.is_array()) throw ShapeError(std::string("`") + key + "` must be a list");
    out.clear();
    out.reserve(j.size());
    for (const Json& item : j) read(item, key, out.emplace_back());
  }
  template <class T, std::size_t N>
  static void read(const Json& j, const char* key, std::array<T, N>& out) {
    if (!j.is_array() || j.size() != N) {
      throw ShapeError(std::string("`") + key + "` must list " + std::to_string(N) + " items");
    }
    for (std::size_t i = 0; i < N; ++i) read(j[i], key, out[i]);
  }
  template <class Enum>
  requires std::is_enum_v<Enum>
  static void read(const Json& j, const char* key, Enum& out) {
    const std::string text = as_string(j, key);
    const std::optional<Enum> value = find_name<Enum>(text);
    if (!value) throw ShapeError("unknown `" + std::string(key) + "`: `" + text + "`");
    out = *value;
  }
  template <class Record>
  static void read(const Json& j, const char* key, Record& out) {
    if (!j.is_object()) throw ShapeError(std::string("`") + key + "` must be an object");
    FieldReader reader(j);
    Record::fields(out, reader);
  }

  const Json& object_;
};

// The alternative of EventBody at `index`, its fields at their defaults.
template <std::size_t... I>
EventBody event_body(std::size_t index, std::index_sequence<I...>) {
  EventBody body;
  (void)((index == I ? (body.emplace<I>(), true) : false) || ...);
  return body;
}

StateRecord read_state(const Json& j) {
  StateRecord record;
  FieldReader reader(j);
  StateRecord::fields(record, reader);
  return record;
}

EventRecord read_event(const Json& j) {
  EventRecord record;
  record.time = as_number(member(j, "t"), "t");
  const std::string kind = as_string(member(j, "event"), "event");
  const std::optional<EventKind> known = find_name<EventKind>(kind);
  if (!known) throw ShapeError("unknown event `" + kind + "`");
  record.body = event_body(static_cast<std::size_t>(*known),
                           std::make_index_sequence<std::variant_size_v<EventBody>>());
  FieldReader reader(j);
  std::visit([&](auto& e) { std::decay_t<decltype(e)>::fields(e, reader); }, record.body);
  return record;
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
    if (!network[t].is_object()) throw ShapeError("a team's `network` must be an object");
    FieldReader reader(network[t]);
    NetworkRecord::fields(end.network[t], reader);
  }
  return end;
}

}  // namespace

// --- writing ---------------------------------------------------------------------------------

void LogWriter::write_header(const LogHeader& h) {
  JsonWriter out = JsonWriter::overwrite(buffer_);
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

void write_members(JsonWriter& out, const StateRecord& record) {
  FieldWriter fields(out);
  StateRecord::fields(record, fields);
}

void write_members(JsonWriter& out, const EventRecord& record) {
  out.key("t").time(record.time);
  out.key("event").string(name(record.kind()));
  FieldWriter fields(out);
  std::visit([&](const auto& e) { std::decay_t<decltype(e)>::fields(e, fields); }, record.body);
}

void write_record(JsonWriter& out, const StateRecord& record) {
  out.begin_object();
  out.key("type").string("state");
  write_members(out, record);
  out.end_object();
}

void write_record(JsonWriter& out, const EventRecord& record) {
  out.begin_object();
  out.key("type").string("event");
  write_members(out, record);
  out.end_object();
}

void LogWriter::write_state(const StateRecord& record) {
  JsonWriter out = JsonWriter::overwrite(buffer_);
  write_record(out, record);
  sink_->write_line(out.written());
}

void LogWriter::write_event(const EventRecord& record) {
  JsonWriter out = JsonWriter::overwrite(buffer_);
  write_record(out, record);
  sink_->write_line(out.written());
}

void LogWriter::write_end(const LogEnd& e) {
  JsonWriter out = JsonWriter::overwrite(buffer_);
  out.begin_object();
  out.key("type").string("end");
  out.key("t").time(e.time);
  out.key("score").begin_array().integer(e.score[0]).integer(e.score[1]).end_array();
  out.key("ticks").integer(e.ticks);
  out.key("physics_steps").integer(e.physics_steps);
  out.key("finished").boolean(e.finished);
  out.key("network").begin_array();
  FieldWriter fields(out);
  for (std::size_t t = 0; t < e.network.size(); ++t) {
    out.begin_object();
    out.key("team").integer(static_cast<std::int64_t>(t));
    NetworkRecord::fields(e.network[t], fields);
    out.end_object();
  }
  out.end_array();
  out.end_object();
  sink_->write_line(out.written());
}

std::string match_config_json(const MatchConfig& c) {
  std::string text;
  JsonWriter out(text);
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
    if (team.start_weights) {  // only then, so that other matches' logs stay as they were
      out.key("start_weights").begin_array();
      for (double w : *team.start_weights) out.number(w);
      out.end_array();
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
  for (const RobotFault& f : c.faults.robot_faults) {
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
  for (const net::Outage& o : c.faults.network_outages) write_outage(out, o);
  out.end_array();
  out.key("leader_crashes").begin_array();
  for (const LeaderCrash& l : c.faults.leader_crashes) {
    out.begin_object();
    out.key("team").integer(l.team);
    out.key("at").number(l.at);
    out.end_object();
  }
  out.end_array();
  out.end_object();
  out.key("trial");
  if (c.trial) {
    write_trial(out, *c.trial);
  } else {
    out.null();
  }
  out.key("coach_schedule").begin_array();
  for (const ScheduledCoachAction& a : c.coach_schedule) write_scheduled(out, a);
  out.end_array();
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
