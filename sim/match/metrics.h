// What a match log says about coordination (docs/log.md; Spaan et al. §5): time per play (their
// Table 3), how much of it the field players agreed on the play, time per role per robot
// (Table 4), time per action type per role (Tables 5 and 6), role changes and the mean ±
// standard deviation of the time between them, role switches per minute, oscillations, time
// in fallback, leader changes, goals. Computed from the log alone (read_match_log), so a log
// recorded yesterday, or by a server, gives the same tables.
//
// Definitions (docs/log.md repeats them for readers of the log):
//  - Times per play, role, action and fallback are sampled from the state records: each record
//    stands for the match time until the next record (the last one: until the end record, or
//    1/state_rate), and counts only when its phase is "playing" (the game clock runs: kickoff
//    set-ups, goal pauses, halftime and timeouts are left out, as a game's 2 x 10 minutes are
//    minutes of play). `played_seconds` is their sum.
//  - Time per play (a team's strategy) is over the field players: each active robot of the team
//    but the profile's fixed goalkeeper (Profile::fixed_goalkeeper, the middle-size league's
//    goalkeeper with its own hardware, as Spaan et al. leave it out of their strategies)
//    contributes an equal share of the interval to the play it runs, so a team that agrees
//    spends the whole interval in its play, and a team split 3-1 spends 3/4 and 1/4 of it. An
//    interval with no field player on the field counts for no play.
//  - Strategy agreement (the team holding one strategy, as Spaan et al.'s robots should): the
//    share of the time of play with a field player of the team on the field in which all of its
//    field players on the field run the same play, sampled like the time per play; 0 when no
//    field player was ever on the field. Under the utility scheme each robot selects the play
//    itself, so this is how often their possession beliefs led them to the same strategy.
//  - Time per role: per robot, while it is on the field; "" is a robot on the field holding no
//    role. Time per action type: per role, summed over the team's robots on the field in it.
//  - A role change is a robot taking a role other than the last role it held (from the
//    role_change events): taking none (leaving the field) is not a change, and X -> none -> X is
//    none, X -> none -> Y one. The time between role changes is the time of play between a
//    robot's consecutive changes in the same half: the play clock (the sampled time in phase
//    "playing", as above, at the event's time) runs only while the ball is in play, so
//    stoppages and halftime are left out, and the first change of the second half starts afresh
//    (an interval is never counted across the half). Pooled over the team's robots, as Spaan et
//    al. pooled their robots and games; its deviation is the sample standard deviation (n - 1),
//    0 below two intervals.
//  - An oscillation is a change B -> A that undoes the robot's previous change A -> B within
//    `oscillation_window` seconds of play (so in the same half). The oscillation share is the
//    oscillations over the changes that could be one, those with an interval: of the changes
//    that follow an earlier change of the robot in the half, the share that reverses it.
//  - Role switches per minute: the team's role changes per minute of match time (events are
//    counted in every phase, so they are divided by the whole match).
//  - A leader change is the team's leader (team_leader_change events: the lowest-numbered robot
//    on the field that believes it leads) passing to a different robot than the one that led
//    last; a spell with no leader (every robot in fallback) between the same robot's spells is
//    not a change, and neither is the first leader.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/match/match_log.h"

namespace huddle::sim::match {

struct MetricsOptions {
  double oscillation_window = 2.0;  // s of play, A -> B -> A within it is an oscillation
};

struct NamedTime {
  std::string name;  // a play, role or action type; "" for none
  double seconds = 0;
};

// Mean and sample standard deviation of a set of durations.
struct Summary {
  int count = 0;
  double mean = 0;    // s
  double stddev = 0;  // s, sample (n - 1); 0 when count < 2
};

struct RobotMetrics {
  int number = 1;
  // Roles of the playbook in its order (every one, zero or not), then any other role the robot
  // held (a replaced playbook's), then "" (on the field with no role) when it occurred.
  std::vector<NamedTime> time_per_role;
  double off_seconds = 0;  // s of play off the field (penalised, crashed)
  int role_changes = 0;
  Summary between_role_changes;
  int oscillations = 0;
  double oscillation_share = 0;  // oscillations / between_role_changes.count; 0 when no interval
  double fallback_seconds = 0;   // s of play in fallback
};

struct RoleActions {
  std::string role;
  double seconds = 0;              // s of play any robot of the team spent in the role
  std::vector<NamedTime> actions;  // action types in behavior's order, then any others
};

struct TeamMetrics {
  int team = 0;
  std::string name;    // the playbook's file name
  std::string scheme;  // "plays", "utility", "greedy"
  int goals = 0;
  // Plays of the playbook in its order (every one), then any other play run.
  std::vector<NamedTime> time_per_play;
  // 0..1: the share of the time of play with a field player on the field in which all the
  // team's field players on the field ran the same play.
  double strategy_agreement = 0;
  std::vector<RobotMetrics> robots;          // by number
  std::vector<RoleActions> time_per_action;  // roles as in RobotMetrics::time_per_role
  int role_changes = 0;
  Summary between_role_changes;  // pooled over the robots
  // Those intervals themselves (s of play), robot by robot in number order, each robot's in
  // time order: what an experiment pools over many matches.
  std::vector<double> role_change_intervals;
  double role_switches_per_minute = 0;
  int oscillations = 0;
  double oscillation_share = 0;  // oscillations / between_role_changes.count; 0 when no interval
  double fallback_seconds = 0;   // robot-seconds of play in fallback, summed over the robots
  int fallback_entries = 0;      // fallback_entered events
  int leader_changes = 0;
  int play_changes = 0;   // play_change events of the team's robots (each robot's own count)
  NetworkRecord network;  // the team's radio over the match (the end record's; zero without one)
  int outcomes = 0;       // outcome events: OUTCOME lines the team's leaders saw happen
  // ADAPT: the team's weights at the last state record, one per play in playbook order; empty
  // without ADAPT.
  std::vector<double> final_weights;
};

struct MatchMetrics {
  std::uint64_t seed = 0;
  std::string profile;
  int team_size = 0;
  double match_seconds = 0;   // s, the end record's time (or the last record's)
  double played_seconds = 0;  // s in phase "playing"
  std::array<int, 2> score = {0, 0};
  double oscillation_window = 0;  // s of play, as used
  std::array<TeamMetrics, 2> teams;
};

MatchMetrics compute_metrics(const MatchLog& log, const MetricsOptions& options = {});

// The metrics as one pretty JSON document (two-space indent, trailing newline): `huddle run
// --json` prints it; docs/log.md gives its shape. Times in seconds, rounded to the millisecond;
// a robot on the field with no role is listed under "(none)". Defined in metrics_json.cpp.
std::string metrics_json(const MatchMetrics& metrics);

// How the metrics name "no role" or "no play" for people: "(none)".
inline constexpr std::string_view kNoneName = "(none)";

}  // namespace huddle::sim::match
