#include "sim/match/metrics.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "sim/behavior/behavior.h"
#include "sim/match/record_names.h"
#include "sim/physics/profile.h"

namespace huddle::sim::match {

namespace {

// A table of named times that keeps a given order first, then names in order of appearance.
class TimeTable {
 public:
  explicit TimeTable(const std::vector<std::string>& order) {
    for (const std::string& name : order) entries_.push_back({name, 0});
  }
  void add(std::string_view name, double seconds) {
    for (NamedTime& entry : entries_) {
      if (entry.name == name) {
        entry.seconds += seconds;
        return;
      }
    }
    entries_.push_back({std::string(name), seconds});
  }
  std::vector<NamedTime> take() { return std::move(entries_); }

 private:
  std::vector<NamedTime> entries_;
};

Summary summarise(const std::vector<double>& values) {
  Summary s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() >= 2) {
    double squares = 0;
    for (double v : values) squares += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  return s;
}

std::vector<std::string> action_order() {
  std::vector<std::string> order;
  for (int a = 0; a < behavior::kActionTypes; ++a) {
    order.emplace_back(name(static_cast<behavior::ActionType>(a)));
  }
  return order;
}

// Per robot, what the role-change rule needs to remember.
struct RoleHistory {
  std::optional<std::string> last_role;  // the last role held (not none)
  std::optional<std::string> before;     // the role the last change left
  double last_change = 0;                // s, the play clock at the last change
  int last_half = 0;                     // the half of the last change
  bool changed = false;                  // a change has been counted
  std::vector<double> intervals;
};

// The play clock, from the state records: where it stood at each record, and how far it runs
// until the next (the record's interval when in play, else 0).
struct ClockMark {
  double time = 0;    // s, match time of the record
  double played = 0;  // s of play before it
  double runs = 0;    // s of play it stands for
  int half = 1;
};
struct PlayTime {
  double played = 0;  // s of play
  int half = 1;
};
PlayTime play_time(const std::vector<ClockMark>& marks, double t) {
  const auto after = std::upper_bound(
      marks.begin(), marks.end(), t, [](double time, const ClockMark& m) { return time < m.time; });
  if (after == marks.begin()) return {0, marks.empty() ? 1 : marks.front().half};
  const ClockMark& m = *(after - 1);
  return {m.played + std::clamp(t - m.time, 0.0, m.runs), m.half};
}

double share(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0; }

}  // namespace

MatchMetrics compute_metrics(const MatchLog& log, const MetricsOptions& options) {
  MatchMetrics metrics;
  metrics.oscillation_window = options.oscillation_window;
  const LogHeader& header = log.header;
  metrics.seed = header.seed;
  metrics.profile = header.profile;
  metrics.team_size = header.team_size;
  const int team_size = std::max(0, header.team_size);
  const double state_period = header.state_rate > 0 ? 1.0 / header.state_rate : 0;

  if (log.end) {
    metrics.match_seconds = log.end->time;
    metrics.score = log.end->score;
  } else if (!log.states.empty()) {
    metrics.match_seconds = log.states.back().time;
    metrics.score = log.states.back().score;
  }

  // --- sampled tables ------------------------------------------------------------------------
  std::array<TimeTable, 2> plays = {TimeTable(header.teams[0].plays),
                                    TimeTable(header.teams[1].plays)};
  std::vector<TimeTable> roles;  // per robot: team * team_size + number - 1
  std::vector<double> off(static_cast<std::size_t>(2 * team_size), 0.0);
  std::vector<double> fallback(static_cast<std::size_t>(2 * team_size), 0.0);
  for (int team = 0; team < 2; ++team) {
    for (int n = 0; n < team_size; ++n) roles.emplace_back(header.teams[team].roles);
  }
  // Per team, role -> action table, roles in the team's order of first appearance in its
  // robots' role tables (kept aligned below).
  std::array<std::vector<std::pair<std::string, TimeTable>>, 2> actions;
  std::array<std::vector<double>, 2> role_seconds;
  for (int team = 0; team < 2; ++team) {
    for (const std::string& role : header.teams[team].roles) {
      actions[team].emplace_back(role, TimeTable(action_order()));
      role_seconds[team].push_back(0);
    }
  }
  const auto robot_index = [&](int team, int number) -> int {
    if (team < 0 || team > 1 || number < 1 || number > team_size) return -1;
    return team * team_size + number - 1;
  };
  // The profile's fixed goalkeeper (none in the legged league) is left out of the time per play.
  const physics::Profile* profile = physics::find_profile(header.profile);
  const int goalkeeper =
      profile != nullptr && profile->fixed_goalkeeper ? profile->goalkeeper_number : 0;
  const auto field_player = [&](const RobotRecord& r) {
    return robot_index(r.team, r.number) >= 0 && r.number != goalkeeper;
  };
  std::vector<ClockMark> clock;
  clock.reserve(log.states.size());
  // Per team, s of play with a field player on the field, and of those, s in which all of them
  // ran the same play.
  std::array<double, 2> fielded_seconds = {0, 0};
  std::array<double, 2> agreed_seconds = {0, 0};

  for (std::size_t i = 0; i < log.states.size(); ++i) {
    const StateRecord& s = log.states[i];
    double until = 0;
    if (i + 1 < log.states.size()) {
      until = log.states[i + 1].time;
    } else if (log.end) {
      until = log.end->time;
    } else {
      until = s.time + state_period;
    }
    const double dt = std::max(0.0, until - s.time);
    const bool playing = s.phase == referee::GamePhase::Playing && dt > 0;
    clock.push_back({s.time, metrics.played_seconds, playing ? dt : 0, s.half});
    if (!playing) continue;
    metrics.played_seconds += dt;
    std::array<int, 2> field_players = {0, 0};
    // Per team, the play of its first field player on the field, and whether all share it.
    std::array<const std::string*, 2> first_play = {nullptr, nullptr};
    std::array<bool, 2> agree = {true, true};
    for (const RobotRecord& r : s.robots) {
      if (!r.active || !field_player(r)) continue;
      const auto team = static_cast<std::size_t>(r.team);
      ++field_players[team];
      if (first_play[team] == nullptr) {
        first_play[team] = &r.play;
      } else if (*first_play[team] != r.play) {
        agree[team] = false;
      }
    }
    for (std::size_t team = 0; team < 2; ++team) {
      if (field_players[team] == 0) continue;
      fielded_seconds[team] += dt;
      if (agree[team]) agreed_seconds[team] += dt;
    }
    for (const RobotRecord& r : s.robots) {
      const int index = robot_index(r.team, r.number);
      if (index < 0) continue;
      const auto team = static_cast<std::size_t>(r.team);
      if (!r.active) {
        off[static_cast<std::size_t>(index)] += dt;
        continue;
      }
      if (field_player(r)) plays[team].add(r.play, dt / field_players[team]);
      roles[static_cast<std::size_t>(index)].add(r.role, dt);
      if (r.fallback) fallback[static_cast<std::size_t>(index)] += dt;
      auto& table = actions[team];
      auto it = std::find_if(table.begin(), table.end(),
                             [&](const auto& entry) { return entry.first == r.role; });
      if (it == table.end()) {
        table.emplace_back(r.role, TimeTable(action_order()));
        role_seconds[team].push_back(0);
        it = table.end() - 1;
      }
      it->second.add(name(r.action), dt);
      role_seconds[team][static_cast<std::size_t>(it - table.begin())] += dt;
    }
  }

  // --- events --------------------------------------------------------------------------------
  std::vector<RoleHistory> history(static_cast<std::size_t>(2 * team_size));
  std::vector<int> robot_changes(static_cast<std::size_t>(2 * team_size), 0);
  std::vector<int> robot_oscillations(static_cast<std::size_t>(2 * team_size), 0);
  std::array<int, 2> goals = {0, 0};
  std::array<int, 2> fallback_entries = {0, 0};
  std::array<int, 2> play_changes = {0, 0};
  std::array<int, 2> outcomes = {0, 0};
  std::array<int, 2> leader_changes = {0, 0};
  std::array<int, 2> last_leader = {-1, -1};
  // The team an event is about, as an index; nullopt for a value no log holds.
  const auto team_index = [](int team) -> std::optional<std::size_t> {
    if (team != 0 && team != 1) return std::nullopt;
    return static_cast<std::size_t>(team);
  };
  for (const EventRecord& e : log.events) {
    if (const auto* goal = e.as<event::Goal>()) {
      if (const auto t = team_index(goal->team)) ++goals[*t];
    } else if (const auto* entered = e.as<event::FallbackEntered>()) {
      if (const auto t = team_index(entered->team)) ++fallback_entries[*t];
    } else if (const auto* play = e.as<event::PlayChange>()) {
      if (const auto t = team_index(play->team)) ++play_changes[*t];
    } else if (const auto* outcome = e.as<event::Outcome>()) {
      if (const auto t = team_index(outcome->team)) ++outcomes[*t];
    } else if (const auto* leader = e.as<event::TeamLeaderChange>()) {
      const auto t = team_index(leader->team);
      if (!t || !leader->to) continue;  // nobody leads for now
      if (last_leader[*t] >= 1 && *leader->to != last_leader[*t]) ++leader_changes[*t];
      last_leader[*t] = *leader->to;
    } else if (const auto* change = e.as<event::RoleChange>()) {
      const int index = robot_index(change->team, change->number);
      if (index < 0) continue;
      const std::string& to = change->to;
      if (to.empty()) continue;  // off the field, or a sequence ran out: not a change
      RoleHistory& h = history[static_cast<std::size_t>(index)];
      if (h.last_role && *h.last_role != to) {
        const PlayTime now = play_time(clock, e.time);
        if (h.changed && h.last_half == now.half) {
          const double interval = now.played - h.last_change;
          h.intervals.push_back(interval);
          if (h.before && *h.before == to && interval <= options.oscillation_window) {
            ++robot_oscillations[static_cast<std::size_t>(index)];
          }
        }
        ++robot_changes[static_cast<std::size_t>(index)];
        h.before = h.last_role;
        h.last_change = now.played;
        h.last_half = now.half;
        h.changed = true;
      }
      h.last_role = to;
    }
  }

  // --- per team ------------------------------------------------------------------------------
  for (int team = 0; team < 2; ++team) {
    const auto t = static_cast<std::size_t>(team);
    TeamMetrics& out = metrics.teams[t];
    out.team = team;
    out.name = header.teams[t].name;
    out.scheme = header.teams[t].scheme;
    out.goals = goals[t];
    out.time_per_play = plays[t].take();
    out.strategy_agreement = fielded_seconds[t] > 0 ? agreed_seconds[t] / fielded_seconds[t] : 0;
    std::vector<double> pooled;
    // A team of TEAM 0 in the header fields no robot (a trial's absent opponents).
    const int fielded = header.teams[t].team_size == 0 ? 0 : team_size;
    for (int number = 1; number <= fielded; ++number) {
      const auto index = static_cast<std::size_t>(robot_index(team, number));
      RobotMetrics robot;
      robot.number = number;
      robot.time_per_role = roles[index].take();
      robot.off_seconds = off[index];
      robot.role_changes = robot_changes[index];
      robot.between_role_changes = summarise(history[index].intervals);
      robot.oscillations = robot_oscillations[index];
      robot.oscillation_share = share(robot.oscillations, robot.between_role_changes.count);
      robot.fallback_seconds = fallback[index];
      pooled.insert(pooled.end(), history[index].intervals.begin(), history[index].intervals.end());
      out.role_changes += robot.role_changes;
      out.oscillations += robot.oscillations;
      out.fallback_seconds += robot.fallback_seconds;
      out.robots.push_back(std::move(robot));
    }
    out.between_role_changes = summarise(pooled);
    out.role_change_intervals = std::move(pooled);
    out.oscillation_share = share(out.oscillations, out.between_role_changes.count);
    out.role_switches_per_minute =
        metrics.match_seconds > 0 ? out.role_changes / (metrics.match_seconds / 60.0) : 0;
    out.fallback_entries = fallback_entries[t];
    out.leader_changes = leader_changes[t];
    out.play_changes = play_changes[t];
    out.outcomes = outcomes[t];
    if (!log.states.empty() && log.states.back().teams[t].adaptation) {
      out.final_weights = log.states.back().teams[t].adaptation->weights;
    }
    if (log.end) out.network = log.end->network[t];
    for (std::size_t r = 0; r < actions[t].size(); ++r) {
      out.time_per_action.push_back(
          RoleActions{actions[t][r].first, role_seconds[t][r], actions[t][r].second.take()});
    }
  }
  return metrics;
}

}  // namespace huddle::sim::match
