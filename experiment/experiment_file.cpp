#include "experiment/experiment_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "compiler/compile.h"
#include "experiment/toml_subset.h"
#include "ir/names.h"
#include "sim/match/fault_words.h"
#include "sim/physics/profile.h"

namespace huddle::experiment {

namespace {

using toml::Entry;
using toml::Value;

// The codes of the experiment file's problems (docs/experiments.md lists them).
constexpr std::string_view kUnknownKey = "EX201";
constexpr std::string_view kWrongType = "EX202";
constexpr std::string_view kBadValue = "EX203";
constexpr std::string_view kMissingKey = "EX204";
constexpr std::string_view kUnknownMeasure = "EX205";
constexpr std::string_view kUnknownPlay = "EX206";
constexpr std::string_view kUnknownTable = "EX207";
constexpr std::string_view kUnreadablePlaybook = "EX301";

constexpr int kMaxTrials = 100000;

struct MeasureDefinition {
  std::string_view name;
  MeasureKind kind;
  std::string_view unit;
  std::string_view description;
  bool per_team;
};

constexpr MeasureDefinition kMeasures[] = {
    {"completion_seconds", MeasureKind::Scalar, "s",
     "time to complete a trial (a goal, the ball over their back line or on a post); none when "
     "it ran out of time",
     false},
    {"end_seconds", MeasureKind::Scalar, "s", "match time at the end of the trial or match", false},
    {"goal_difference", MeasureKind::Scalar, "", "home goals minus away goals", false},
    {"goals", MeasureKind::Scalar, "", "goals scored", true},
    {"role_changes_per_minute", MeasureKind::Scalar, "1/min",
     "role changes per minute of match time", true},
    {"between_role_changes", MeasureKind::Samples, "s",
     "time of play between a robot's consecutive role changes, pooled over robots and trials",
     true},
    {"mean_between_role_changes", MeasureKind::Scalar, "s",
     "each trial's mean time of play between role changes; none without an interval", true},
    {"reversals", MeasureKind::Scalar, "",
     "role changes that undo the previous one within 2 s of play (A -> B -> A)", true},
    {"reversal_share", MeasureKind::Scalar, "",
     "reversals over the role changes that follow another", true},
    {"fallback_seconds", MeasureKind::Scalar, "s",
     "robot-seconds of play in fallback (the default play, for want of a broadcast)", true},
    {"leader_changes", MeasureKind::Scalar, "", "the team's leader passing to another robot", true},
    {"strategy_agreement", MeasureKind::Scalar, "",
     "share of the time of play in which the field players ran the same play", true},
    {"time_per_play", MeasureKind::Breakdown, "s", "time of play per play (Spaan et al.'s Table 3)",
     true},
    {"time_per_role", MeasureKind::Breakdown, "s", "robot-seconds of play per role (Table 4)",
     true},
    {"time_per_action", MeasureKind::Breakdown, "s",
     "robot-seconds of play per role and action (Tables 5 and 6), named ROLE/ACTION", true},
};

constexpr std::string_view kTeamPrefixes[] = {"home.", "away."};

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i == 0 ? "" : ", ") + ("`" + names[i] + "`");
  }
  return out;
}

// A value as the results name it: as written, arrays as [a, b], strings without quotes.
std::string spelling(const Value& v) {
  switch (v.kind) {
    case Value::Kind::String:
      return v.text;
    case Value::Kind::Number:
      return v.text;
    case Value::Kind::Boolean:
      return v.boolean ? "true" : "false";
    case Value::Kind::Array: {
      std::string out = "[";
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        out += (i == 0 ? "" : ", ") + spelling(v.items[i]);
      }
      return out + "]";
    }
  }
  return "";
}

// What the file's checks collect: problems without repeats (the defaults are applied to every
// configuration, and a bad default should be reported once).
class Problems {
 public:
  void add(std::string_view code, const diag::SourceRange& range, std::string message) {
    const auto key = std::make_tuple(range.file, range.line, range.column, message);
    if (!seen_.insert(key).second) return;
    list_.push_back(toml::problem(code, range, std::move(message)));
  }
  void add(diag::Diagnostic d) { list_.push_back(std::move(d)); }
  bool empty() const { return list_.empty(); }
  std::vector<diag::Diagnostic> take() { return std::move(list_); }

 private:
  std::set<std::tuple<diag::FileId, std::uint32_t, std::uint32_t, std::string>> seen_;
  std::vector<diag::Diagnostic> list_;
};

// Typed readers of one value; each reports what it wanted and returns nullopt.
class Reader {
 public:
  explicit Reader(Problems& problems) : problems_(problems) {}

  std::optional<double> number(const Entry& e, const Value& v, double min, double max,
                               std::string_view range_words) {
    if (v.kind != Value::Kind::Number) return wrong_type(e, v, "a number");
    if (v.number < min || v.number > max) {
      problems_.add(kBadValue, v.range,
                    "`" + e.key + "` must be " + std::string(range_words) + ", not " + v.text);
      return std::nullopt;
    }
    return v.number;
  }
  std::optional<double> number(const Entry& e, double min, double max,
                               std::string_view range_words) {
    return number(e, e.value, min, max, range_words);
  }
  std::optional<std::int64_t> whole(const Entry& e, const Value& v, std::int64_t min,
                                    std::int64_t max) {
    if (v.kind != Value::Kind::Number) return wrong_type(e, v, "a whole number");
    if (v.number != std::floor(v.number) || v.number < static_cast<double>(min) ||
        v.number > static_cast<double>(max)) {
      problems_.add(kBadValue, v.range,
                    "`" + e.key + "` must be a whole number from " + std::to_string(min) + " to " +
                        std::to_string(max) + ", not " + v.text);
      return std::nullopt;
    }
    return static_cast<std::int64_t>(v.number);
  }
  std::optional<std::string> string(const Entry& e, const Value& v) {
    if (v.kind != Value::Kind::String) return wrong_type(e, v, "a string");
    return v.text;
  }
  std::optional<bool> boolean(const Entry& e) {
    if (e.value.kind != Value::Kind::Boolean) return wrong_type(e, e.value, "true or false");
    return e.value.boolean;
  }
  // An array, each item of which `item` reads; nullopt when the value or any item is bad.
  template <class T>
  std::optional<std::vector<T>> array(const Entry& e, std::string_view what,
                                      const std::function<std::optional<T>(const Value&)>& item) {
    if (e.value.kind != Value::Kind::Array) return wrong_type(e, e.value, what);
    std::vector<T> out;
    bool ok = true;
    for (const Value& v : e.value.items) {
      auto read = item(v);
      if (!read) {
        ok = false;
        continue;
      }
      out.push_back(std::move(*read));
    }
    if (!ok) return std::nullopt;
    return out;
  }
  // A fixed-size array of a tuple (e.g. [at, "Play"]): checks its length.
  bool tuple(const Entry& e, const Value& v, std::size_t size, std::string_view form) {
    if (v.kind != Value::Kind::Array || v.items.size() != size) {
      problems_.add(
          kWrongType, v.range,
          "each item of `" + e.key + "` must be " + std::string(form) + ", not " +
              (v.kind == Value::Kind::Array ? "an array of " + std::to_string(v.items.size())
                                            : std::string(toml::kind_name(v.kind))));
      return false;
    }
    return true;
  }

  std::nullopt_t wrong_type(const Entry& e, const Value& v, std::string_view wanted) {
    problems_.add(kWrongType, v.range,
                  "`" + e.key + "` must be " + std::string(wanted) + ", not " +
                      std::string(toml::kind_name(v.kind)));
    return std::nullopt;
  }

  Problems& problems() { return problems_; }

 private:
  Problems& problems_;
};

// A configuration as the file's keys build it, before its playbooks are compiled.
struct Draft {
  ConfigurationSpec spec;
  std::array<std::optional<Entry>, 2> playbook_entries;  // home, away: where each was named
  bool trial = false;
  // The trial set-up keys given (checked against `trial`): key and where.
  std::vector<std::pair<std::string, diag::SourceRange>> trial_keys;
  std::vector<std::pair<std::string, diag::SourceRange>> scheduled_plays;
  // Where each of the options' robot faults was written (an item of `faults`), in their order:
  // a robot beyond its team is known only once the playbooks are.
  std::vector<diag::SourceRange> robot_fault_items;
};

const std::vector<std::string>& configuration_keys() {
  static const std::vector<std::string> keys = {"home",
                                                "away",
                                                "home_scheme",
                                                "away_scheme",
                                                "home_greedy_hysteresis",
                                                "away_greedy_hysteresis",
                                                "profile",
                                                "half_seconds",
                                                "halftime_seconds",
                                                "latency",
                                                "jitter",
                                                "loss",
                                                "penalty_rate",
                                                "crash_rate",
                                                "faults",
                                                "trial",
                                                "opponents",
                                                "ball",
                                                "start",
                                                "time_limit",
                                                "end_on_goal",
                                                "end_on_back_line",
                                                "end_on_post",
                                                "force",
                                                "weights",
                                                "alternate",
                                                "alternate_every",
                                                "league"};
  return keys;
}

// Matches in one league: enough for any learning run, few enough that a trial stays a trial.
constexpr long long kMaxLeague = 1000;

bool is_trial_key(std::string_view key) {
  return key == "opponents" || key == "ball" || key == "start" || key == "time_limit" ||
         key == "end_on_goal" || key == "end_on_back_line" || key == "end_on_post";
}

// Applies one configuration key to `draft`. False when the key is unknown.
bool apply(const Entry& e, Draft& draft, Reader& r) {
  ConfigurationSpec& c = draft.spec;
  sim::match::MatchOptions& o = c.options;
  const std::string& k = e.key;
  const double kInf = std::numeric_limits<double>::infinity();
  TrialSpec& t = draft.spec.trial ? *draft.spec.trial : draft.spec.trial.emplace();
  if (is_trial_key(k)) draft.trial_keys.emplace_back(k, e.key_range);

  if (k == "home" || k == "away") {
    const int team = k == "home" ? 0 : 1;
    if (auto path = r.string(e, e.value)) {
      c.teams[team].playbook_path = *path;
      draft.playbook_entries[team] = e;
    }
  } else if (k == "home_scheme" || k == "away_scheme") {
    if (auto name = r.string(e, e.value)) {
      if (auto scheme = ir::find_scheme(*name)) {
        c.teams[k == "home_scheme" ? 0 : 1].scheme = *scheme;
      } else {
        r.problems().add(kBadValue, e.value.range,
                         "`" + k + "` must be `plays`, `utility` or `greedy`, not `" + *name + "`");
      }
    }
  } else if (k == "home_greedy_hysteresis" || k == "away_greedy_hysteresis") {
    if (auto s = r.number(e, 0, kInf, ">= 0 (s)")) {
      c.teams[k == "home_greedy_hysteresis" ? 0 : 1].greedy_hysteresis = *s;
    }
  } else if (k == "profile") {
    if (auto name = r.string(e, e.value)) {
      if (sim::physics::find_profile(*name)) {
        o.profile = *name;
      } else {
        r.problems().add(kBadValue, e.value.range,
                         "`profile` must be `legged` or `midsize`, not `" + *name + "`");
      }
    }
  } else if (k == "half_seconds") {
    if (auto s = r.number(e, 1e-3, kInf, "> 0 (s)")) o.half_seconds = *s;
  } else if (k == "halftime_seconds") {
    if (auto s = r.number(e, 0, kInf, ">= 0 (s)")) o.halftime_seconds = *s;
  } else if (k == "latency" || k == "jitter") {
    if (auto s = r.number(e, 0, kInf, ">= 0 (s)")) (k == "latency" ? o.latency : o.jitter) = *s;
  } else if (k == "loss") {
    if (auto f = r.number(e, 0, 1, "a fraction from 0 to 1")) o.loss = *f;
  } else if (k == "penalty_rate" || k == "crash_rate") {
    if (auto f = r.number(e, 0, kInf, ">= 0 (per robot per minute of play)")) {
      (k == "penalty_rate" ? o.penalty_rate : o.crash_rate) = *f;
    }
  } else if (k == "faults") {
    // A configuration's faults replace its defaults' (a rate among them sets that rate, as
    // `penalty_rate` does); each item is a fault file's line (sim/match/fault_words.h).
    o.faults = {};
    draft.robot_fault_items.clear();
    r.array<bool>(e, "an array of faults, each \"WORD VALUE\" (e.g. \"crash away:3@120\")",
                  [&](const Value& v) -> std::optional<bool> {
                    auto line = r.string(e, v);
                    if (!line) return std::nullopt;
                    if (auto problem = sim::match::add_fault_line(*line, o)) {
                      r.problems().add(kBadValue, v.range, "`faults`: " + *problem);
                      return std::nullopt;
                    }
                    draft.robot_fault_items.resize(o.faults.robot_faults.size(), v.range);
                    return true;
                  });
  } else if (k == "trial") {
    if (auto b = r.boolean(e)) draft.trial = *b;
  } else if (k == "opponents") {
    if (auto b = r.boolean(e)) t.opponents = *b;
  } else if (k == "end_on_goal" || k == "end_on_back_line" || k == "end_on_post") {
    if (auto b = r.boolean(e)) {
      (k == "end_on_goal"   ? t.end_on_goal
       : k == "end_on_post" ? t.end_on_post
                            : t.end_on_back_line) = *b;
    }
  } else if (k == "time_limit") {
    if (auto s = r.number(e, 1e-3, kInf, "> 0 (s)")) t.time_limit = *s;
  } else if (k == "ball") {
    if (e.value.kind != Value::Kind::Array || e.value.items.size() != 2) {
      r.wrong_type(e, e.value, "[x, y], field-relative (-1 to 1 each)");
    } else {
      auto x = r.number(e, e.value.items[0], -1, 1, "from -1 to 1 (field-relative)");
      auto y = r.number(e, e.value.items[1], -1, 1, "from -1 to 1 (field-relative)");
      if (x && y) t.ball = std::make_pair(*x, *y);
    }
  } else if (k == "start") {
    const std::string form = "[NUMBER, x, y, heading] (field-relative x and y, heading in rad)";
    auto starts = r.array<TrialSpec::Start>(
        e, "an array of " + form, [&](const Value& v) -> std::optional<TrialSpec::Start> {
          if (!r.tuple(e, v, 4, form)) return std::nullopt;
          auto n = r.whole(e, v.items[0], 1, ir::kMaxTeamSize);
          auto x = r.number(e, v.items[1], -1, 1, "from -1 to 1 (field-relative)");
          auto y = r.number(e, v.items[2], -1, 1, "from -1 to 1 (field-relative)");
          auto h = r.number(e, v.items[3], -10, 10, "an angle in rad");
          if (!n || !x || !y || !h) return std::nullopt;
          return TrialSpec::Start{static_cast<int>(*n), *x, *y, *h};
        });
    if (starts) t.start = std::move(*starts);
  } else if (k == "force") {
    const std::string form = "[SECONDS, \"PLAY\"]";
    auto forces = r.array<ScheduleSpec::Force>(
        e, "an array of " + form, [&](const Value& v) -> std::optional<ScheduleSpec::Force> {
          if (!r.tuple(e, v, 2, form)) return std::nullopt;
          auto at = r.number(e, v.items[0], 0, kInf, ">= 0 (s)");
          auto play = r.string(e, v.items[1]);
          if (!at || !play) return std::nullopt;
          draft.scheduled_plays.emplace_back(*play, v.items[1].range);
          return ScheduleSpec::Force{*at, *play};
        });
    if (forces) c.schedule.force = std::move(*forces);
  } else if (k == "weights") {
    const std::string form = "[SECONDS, \"PLAY\", WEIGHT]";
    auto weights = r.array<ScheduleSpec::Weight>(
        e, "an array of " + form, [&](const Value& v) -> std::optional<ScheduleSpec::Weight> {
          if (!r.tuple(e, v, 3, form)) return std::nullopt;
          auto at = r.number(e, v.items[0], 0, kInf, ">= 0 (s)");
          auto play = r.string(e, v.items[1]);
          auto weight = r.number(e, v.items[2], 0, kInf, ">= 0");
          if (!at || !play || !weight) return std::nullopt;
          draft.scheduled_plays.emplace_back(*play, v.items[1].range);
          return ScheduleSpec::Weight{*at, *play, *weight};
        });
    if (weights) c.schedule.weights = std::move(*weights);
  } else if (k == "alternate") {
    auto plays = r.array<std::string>(e, "an array of play names",
                                      [&](const Value& v) -> std::optional<std::string> {
                                        auto play = r.string(e, v);
                                        if (play)
                                          draft.scheduled_plays.emplace_back(*play, v.range);
                                        return play;
                                      });
    if (plays) c.schedule.alternate = std::move(*plays);
  } else if (k == "alternate_every") {
    if (auto s = r.number(e, 1e-3, kInf, "> 0 (s)")) c.schedule.alternate_every = *s;
  } else if (k == "league") {
    if (auto n = r.whole(e, e.value, 1, kMaxLeague)) c.league = static_cast<int>(*n);
  } else {
    return false;
  }
  return true;
}

void unknown_key(const Entry& e, std::string_view where, const std::vector<std::string>& known,
                 Problems& problems) {
  problems.add(kUnknownKey, e.key_range,
               "unknown key `" + e.key + "` in " + std::string(where) +
                   " (known: " + join_names(known) + ")");
}

// The compiled playbooks, each file compiled once however many configurations name it.
class PlaybookCache {
 public:
  PlaybookCache(diag::SourceManager& sources, Problems& problems)
      : sources_(sources), problems_(problems) {}

  std::shared_ptr<const ir::Playbook> get(const std::string& path, const diag::SourceRange& at) {
    if (auto it = compiled_.find(path); it != compiled_.end()) return it->second;
    compiler::FileCompileOutput compiled = compiler::compile_file(sources_, path);
    std::shared_ptr<const ir::Playbook> playbook;
    if (compiled.read_error) {
      problems_.add(kUnreadablePlaybook, at, *compiled.read_error);
    } else if (!compiled.output.playbook) {
      problems_.add(kUnreadablePlaybook, at, "playbook `" + path + "` has errors (below)");
      for (const diag::Diagnostic& d : compiled.output.diagnostics.all()) {
        if (d.severity == diag::Severity::Error) problems_.add(d);
      }
    } else {
      playbook = std::make_shared<const ir::Playbook>(std::move(*compiled.output.playbook));
    }
    compiled_.emplace(path, playbook);
    return playbook;
  }

 private:
  diag::SourceManager& sources_;
  Problems& problems_;
  std::map<std::string, std::shared_ptr<const ir::Playbook>> compiled_;
};

std::string resolve(const std::string& folder, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || folder.empty()) return path;
  return (std::filesystem::path(folder) / p).lexically_normal().string();
}

bool has_play(const ir::Playbook& playbook, std::string_view play) {
  return std::any_of(playbook.plays.begin(), playbook.plays.end(),
                     [&](const ir::Play& p) { return p.name == play; });
}

// Checks a drafted configuration whole and compiles its playbooks.
void finish(Draft& draft, const std::string& folder, const diag::SourceRange& where,
            PlaybookCache& playbooks, Problems& problems) {
  ConfigurationSpec& c = draft.spec;
  if (!draft.trial) {
    for (const auto& [key, range] : draft.trial_keys) {
      problems.add(kBadValue, range,
                   "`" + key + "` sets up a trial, but `" + c.info.name +
                       "` is a match: add `trial = true`");
    }
    c.trial.reset();
  }
  const bool needs_away = !c.trial || c.trial->opponents;
  for (int team = 0; team < 2; ++team) {
    const char* key = team == 0 ? "home" : "away";
    if (!draft.playbook_entries[team]) {
      if (team == 0 || needs_away) {
        problems.add(kMissingKey, where,
                     "configuration `" + c.info.name + "` names no `" + key + "` playbook");
      }
      continue;
    }
    TeamSpec& t = c.teams[team];
    t.playbook_path = resolve(folder, t.playbook_path);
    if (team == 1 && !needs_away) {
      problems.add(kBadValue, draft.playbook_entries[team]->key_range,
                   "`away` plays no part in a trial without opponents (`opponents = false`)");
      t.playbook_path.clear();
      continue;
    }
    t.playbook = playbooks.get(t.playbook_path, draft.playbook_entries[team]->value.range);
    if (t.playbook && t.greedy_hysteresis) {
      auto copy = std::make_shared<ir::Playbook>(*t.playbook);
      copy->greedy_hysteresis = *t.greedy_hysteresis;
      t.playbook = std::move(copy);
    }
  }
  const auto& home = c.teams[0].playbook;
  if (home) {
    for (const auto& [play, range] : draft.scheduled_plays) {
      if (has_play(*home, play)) continue;
      std::vector<std::string> names;
      for (const ir::Play& p : home->plays) names.push_back(p.name);
      problems.add(kUnknownPlay, range,
                   "unknown play `" + play + "` in the home playbook `" + home->source +
                       "` (its plays: " + join_names(names) + ")");
    }
    if (c.trial) {
      for (const TrialSpec::Start& s : c.trial->start) {
        if (s.number > home->team_size) {
          problems.add(kBadValue, where,
                       "configuration `" + c.info.name + "` starts robot " +
                           std::to_string(s.number) + ", but `" + home->source + "` fields TEAM " +
                           std::to_string(home->team_size));
        }
      }
    }
  }
  const std::vector<sim::match::RobotFault>& robot_faults = c.options.faults.robot_faults;
  for (std::size_t i = 0; i < robot_faults.size(); ++i) {
    const auto robot = robot_faults[i].robot;
    const char* side = robot.team == 0 ? "home" : "away";
    const auto& playbook = c.teams[robot.team].playbook;
    if (robot.team == 1 && !needs_away) {
      problems.add(kBadValue, draft.robot_fault_items[i],
                   "`faults`: the away team fields no robot in a trial without opponents");
    } else if (playbook && robot.number > playbook->team_size) {
      problems.add(kBadValue, draft.robot_fault_items[i],
                   "`faults`: no robot " + std::to_string(robot.number) + " in the " + side +
                       " team: `" + playbook->source + "` fields TEAM " +
                       std::to_string(playbook->team_size));
    }
  }
  if (!c.schedule.alternate.empty() && c.schedule.alternate_every <= 0) {
    problems.add(kMissingKey, where,
                 "configuration `" + c.info.name +
                     "` alternates plays but gives no "
                     "`alternate_every`");
  }
}

struct SweepAxis {
  const Entry* entry;
  std::vector<Value> values;
};

}  // namespace

std::vector<MeasureInfo> known_measures() {
  std::vector<MeasureInfo> out;
  for (const MeasureDefinition& m : kMeasures) {
    if (!m.per_team) {
      out.push_back({std::string(m.name), m.kind, std::string(m.unit), std::string(m.description)});
    }
  }
  for (std::string_view prefix : kTeamPrefixes) {
    for (const MeasureDefinition& m : kMeasures) {
      if (m.per_team) {
        out.push_back({std::string(prefix) + std::string(m.name), m.kind, std::string(m.unit),
                       std::string(prefix.substr(0, 4)) + ": " + std::string(m.description)});
      }
    }
  }
  // Every measure again over a league's later half: what a learning run has learnt, beside its
  // mean over the whole league, which counts the matches it learnt in.
  const std::size_t whole_trial = out.size();
  for (std::size_t i = 0; i < whole_trial; ++i) {
    MeasureInfo late = out[i];
    late.name = std::string(kLatePrefix) + late.name;
    late.description = "over a league's later half: " + late.description;
    out.push_back(std::move(late));
  }
  return out;
}

ExperimentFileOutput read_experiment_text(diag::SourceManager& sources, const std::string& name,
                                          std::string text, const std::string& folder) {
  ExperimentFileOutput out;
  const diag::FileId file = sources.add(name, std::move(text));
  std::vector<diag::Diagnostic> syntax;
  const std::vector<toml::Table> tables = toml::parse(sources, file, syntax);
  Problems problems;
  for (diag::Diagnostic& d : syntax) problems.add(std::move(d));
  Reader r(problems);

  ExperimentSpec spec;
  ExperimentInfo& info = spec.info;
  info.name = std::filesystem::path(name).stem().string();
  const diag::SourceRange file_start{file, 1, 1, 1, 2};

  // The root: the experiment itself.
  bool has_trials = false;
  const std::vector<MeasureInfo> measures = known_measures();
  for (const Entry& e : tables[0].entries) {
    if (e.key == "title") {
      if (auto s = r.string(e, e.value)) info.title = *s;
    } else if (e.key == "seed") {
      if (auto n = r.whole(e, e.value, 0, std::int64_t{1} << 53)) {
        info.seed = static_cast<std::uint64_t>(*n);
      }
    } else if (e.key == "trials") {
      if (auto n = r.whole(e, e.value, 1, kMaxTrials)) {
        info.trials = static_cast<int>(*n);
        has_trials = true;
      }
    } else if (e.key == "confidence") {
      if (auto c = r.number(e, e.value, 0.5, 0.999, "from 0.5 to 0.999")) info.confidence = *c;
    } else if (e.key == "measures") {
      auto names = r.array<std::string>(
          e, "an array of measure names", [&](const Value& v) -> std::optional<std::string> {
            auto s = r.string(e, v);
            if (!s) return s;
            const auto it = std::find_if(measures.begin(), measures.end(),
                                         [&](const MeasureInfo& m) { return m.name == *s; });
            if (it == measures.end()) {
              problems.add(kUnknownMeasure, v.range,
                           "unknown measure `" + *s + "` (docs/experiments.md lists them)");
              return std::nullopt;
            }
            info.measures.push_back(*it);
            return s;
          });
      (void)names;
    } else {
      unknown_key(e, "the experiment", {"title", "seed", "trials", "confidence", "measures"},
                  problems);
    }
  }
  if (!has_trials) problems.add(kMissingKey, file_start, "the experiment gives no `trials`");
  if (info.measures.empty()) {
    problems.add(kMissingKey, file_start, "the experiment names no `measures`");
  }

  // The tables: defaults, the sweep, the configurations.
  const toml::Table* defaults = nullptr;
  std::vector<SweepAxis> sweep;
  std::vector<const toml::Table*> configurations;
  for (std::size_t i = 1; i < tables.size(); ++i) {
    const toml::Table& t = tables[i];
    if (t.path == std::vector<std::string>{"defaults"}) {
      defaults = &t;
    } else if (t.path == std::vector<std::string>{"sweep"}) {
      for (const Entry& e : t.entries) {
        if (std::find(configuration_keys().begin(), configuration_keys().end(), e.key) ==
            configuration_keys().end()) {
          unknown_key(e, "[sweep]", configuration_keys(), problems);
        } else if (e.key == "faults") {
          // A sweep's values are single values, and a configuration's faults are a list.
          problems.add(kBadValue, e.key_range,
                       "`faults` cannot be swept: give each set of faults its own "
                       "`[configuration.NAME]`");
        } else if (e.value.kind != Value::Kind::Array || e.value.items.empty()) {
          problems.add(kWrongType, e.value.range,
                       "a sweep's `" + e.key + "` must be a non-empty array of its values");
        } else {
          sweep.push_back({&e, e.value.items});
          info.sweep_axes.push_back(e.key);
        }
      }
    } else if (t.path.size() == 2 && t.path[0] == "configuration") {
      configurations.push_back(&t);
    } else {
      std::string joined;
      for (const std::string& part : t.path) joined += (joined.empty() ? "" : ".") + part;
      problems.add(kUnknownTable, t.range,
                   "unknown table `[" + joined +
                       "]` (known: `[defaults]`, `[sweep]`, `[configuration.NAME]`)");
    }
  }
  if (configurations.empty()) {
    problems.add(kMissingKey, file_start, "the experiment has no `[configuration.NAME]`");
  }

  PlaybookCache playbooks(sources, problems);
  // Every combination of the sweep's values, the first axis slowest.
  std::size_t combinations = 1;
  for (const SweepAxis& axis : sweep) combinations *= axis.values.size();
  for (const toml::Table* table : configurations) {
    for (std::size_t combination = 0; combination < combinations; ++combination) {
      Draft draft;
      draft.spec.info.name = table->path[1];
      auto apply_all = [&](const toml::Table& t, bool record) {
        for (const Entry& e : t.entries) {
          if (!apply(e, draft, r)) {
            unknown_key(e, t.path.size() == 1 ? "[defaults]" : "a configuration",
                        configuration_keys(), problems);
          } else if (record) {
            draft.spec.info.parameters.push_back({e.key, spelling(e.value)});
          }
        }
      };
      if (defaults) apply_all(*defaults, false);
      apply_all(*table, true);
      std::size_t rest = combination;
      std::vector<std::size_t> picks(sweep.size());
      for (std::size_t a = sweep.size(); a-- > 0;) {
        picks[a] = rest % sweep[a].values.size();
        rest /= sweep[a].values.size();
      }
      for (std::size_t a = 0; a < sweep.size(); ++a) {
        Entry e = *sweep[a].entry;
        e.value = sweep[a].values[picks[a]];
        apply(e, draft, r);
        draft.spec.info.parameters.push_back({e.key, spelling(e.value)});
        draft.spec.info.name += " " + e.key + "=" + spelling(e.value);
      }
      finish(draft, folder, table->range, playbooks, problems);
      info.configurations.push_back(draft.spec.info);
      spec.configurations.push_back(std::move(draft.spec));
    }
  }

  if (problems.empty()) out.experiment = std::move(spec);
  out.problems = problems.take();
  return out;
}

ReadExperimentOutput read_experiment_file(diag::SourceManager& sources, const std::string& path) {
  ReadExperimentOutput out;
  std::string error;
  auto text = diag::read_file(path, error);
  if (!text) {
    out.read_error = "cannot read " + path + ": " + error;
    return out;
  }
  const std::string folder = std::filesystem::path(path).parent_path().string();
  out.output = read_experiment_text(sources, path, std::move(*text), folder);
  return out;
}

}  // namespace huddle::experiment
