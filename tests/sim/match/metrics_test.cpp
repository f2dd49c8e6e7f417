// Metrics from a hand-made log whose counts are known: every table and count of metrics.h
// against what the definitions give for it.
#include "sim/match/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "match_test_support.h"
#include "sim/match/match_log.h"
#include "sim/match/record_names.h"

namespace huddle::sim::match {
namespace {

// Team 0, two robots, states once a second from t = 0 (kickoff) to t = 10 (full time), played
// from t = 1 to 10, 9 s:
//   t 1-4   both run P; robot 1 holds A (moving), robot 2 holds B (seeking)
//   t 5-6   robot 1 runs Q, robot 2 still P and in fallback
//   t 7-8   robot 2 off the field; robot 1 runs Q in B (chasing)
//   t 9     both run Q; robot 1 B (chasing), robot 2 back with no role yet (standing)
// Team 1: two robots running P in A the whole time.
struct Sample {
  const char* play1;
  const char* role1;
  const char* action1;
  const char* play2;
  const char* role2;
  const char* action2;
  bool active2;
  bool fallback2;
};

std::string make_log() {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(
      testing_support::hand_made_header("legged", 2, 5, "plays", {"P", "Q"}, {"A", "B"}));

  const auto event = [&](double t, EventBody body) { writer.write_event({t, std::move(body)}); };
  const auto role = [&](double t, int number, std::string from, std::string to) {
    event(t, event::RoleChange{0, number, std::move(from), std::move(to), coord::Reason::Selected});
  };
  const auto leader = [&](double t, std::optional<int> from, std::optional<int> to) {
    event(t, event::TeamLeaderChange{0, from, to});
  };
  const std::string none;
  const auto name = [](const char* n) { return std::string(n); };
  const std::optional<int> nobody;
  const auto robot = [](int n) { return std::optional<int>(n); };

  const Sample samples[11] = {
      {"P", "A", "stand", "P", "B", "stand", true, false},  // t 0: kickoff, not counted
      {"P", "A", "move", "P", "B", "seek", true, false},
      {"P", "A", "move", "P", "B", "seek", true, false},
      {"P", "A", "move", "P", "B", "seek", true, false},
      {"P", "A", "move", "P", "B", "seek", true, false},
      {"Q", "A", "move", "P", "B", "seek", true, true},
      {"Q", "A", "move", "P", "B", "seek", true, true},
      {"Q", "B", "chase", "Q", "", "stand", false, false},
      {"Q", "B", "chase", "Q", "", "stand", false, false},
      {"Q", "B", "chase", "Q", "", "stand", true, false},
      {"Q", "B", "chase", "Q", "", "stand", true, false},  // t 10: full time, not counted
  };
  for (int t = 0; t <= 10; ++t) {
    const Sample& s = samples[t];
    StateRecord state;
    state.time = t;
    state.phase = t == 0    ? referee::GamePhase::Kickoff
                  : t == 10 ? referee::GamePhase::FullTime
                            : referee::GamePhase::Playing;
    for (int team = 0; team < 2; ++team) {
      for (int number = 1; number <= 2; ++number) {
        RobotRecord r;
        r.team = team;
        r.number = number;
        if (team == 1) {
          r.play = "P";
          r.role = "A";
          r.action = behavior::ActionType::Move;
        } else if (number == 1) {
          r.play = s.play1;
          r.role = s.role1;
          r.action = *find_name<behavior::ActionType>(s.action1);
        } else {
          r.play = s.play2;
          r.role = s.role2;
          r.action = *find_name<behavior::ActionType>(s.action2);
          r.active = s.active2;
          r.fallback = s.fallback2;
        }
        state.robots.push_back(r);
      }
    }
    writer.write_state(state);

    // The events of the second that follows this state.
    switch (t) {
      case 0:
        role(0.5, 1, none, name("A"));  // the first role is not a change
        role(0.5, 2, none, name("B"));
        leader(0.5, nobody, robot(1));  // nor is the first leader
        break;
      case 1:
        role(2.0, 1, name("A"), name("B"));  // change 1
        break;
      case 2:
        role(3.0, 1, name("B"), name("A"));  // change 2, 1.0 s later: undoes change 1, oscillation
        event(3.3, event::Goal{0, {1, 0}, {}});
        break;
      case 3:
        leader(4.0, robot(1), nobody);
        break;
      case 4:
        leader(5.0, nobody, robot(1));  // the same robot again: no change
        event(5.0, event::FallbackEntered{0, 2, "P", "P", coord::Reason::Fallback});
        event(5.0, event::PlayChange{0, 1, "P", "Q", coord::Reason::Selected});
        break;
      case 6:
        role(6.5, 1, name("A"), name("B"));  // change 3, 3.5 s later: back to B, but too late
        role(6.8, 2, name("B"), none);       // off the field: not a change
        leader(7.0, robot(1), robot(2));     // leader change 1
        event(7.0, event::PlayChange{0, 2, "P", "Q", coord::Reason::Broadcast});
        break;
      case 7:
        leader(8.0, robot(2), nobody);
        break;
      case 8:
        role(8.5, 2, none, name("B"));  // back in B: not a change
        event(8.8, event::Goal{1, {1, 1}, {}});
        leader(9.0, nobody, robot(1));  // leader change 2: another robot than the last leader
        break;
      case 9:
        role(9.2, 2, name("B"), name("A"));  // robot 2's one change
        break;
      default:
        break;
    }
  }
  LogEnd end;
  end.time = 10;
  end.score = {1, 1};
  end.finished = true;
  end.network[0].sent = 42;
  writer.write_end(end);
  return sink.take();
}

double seconds(const std::vector<NamedTime>& table, const std::string& name) {
  for (const NamedTime& entry : table) {
    if (entry.name == name) return entry.seconds;
  }
  return -1;
}

class MetricsTest : public testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    auto log = read_match_log(make_log(), error);
    ASSERT_TRUE(log) << error;
    metrics_ = compute_metrics(*log);
  }
  MatchMetrics metrics_;
};

TEST_F(MetricsTest, CountsOnlyTimeInPlay) {
  EXPECT_DOUBLE_EQ(metrics_.match_seconds, 10);
  EXPECT_DOUBLE_EQ(metrics_.played_seconds, 9);
  EXPECT_EQ(metrics_.score, (std::array<int, 2>{1, 1}));
  EXPECT_EQ(metrics_.teams[0].goals, 1);
  EXPECT_EQ(metrics_.teams[1].goals, 1);
}

TEST_F(MetricsTest, TimePerPlaySplitsATeamThatDisagrees) {
  const auto& plays = metrics_.teams[0].time_per_play;
  ASSERT_EQ(plays.size(), 2u);
  EXPECT_EQ(plays[0].name, "P");          // the playbook's order
  EXPECT_DOUBLE_EQ(plays[0].seconds, 5);  // 4 s together, half of 2 s split
  EXPECT_DOUBLE_EQ(plays[1].seconds, 4);  // half of 2 s, 2 s alone, 1 s together
  EXPECT_DOUBLE_EQ(seconds(metrics_.teams[1].time_per_play, "P"), 9);
  EXPECT_DOUBLE_EQ(seconds(metrics_.teams[1].time_per_play, "Q"), 0);
}

// Team 0 agrees 4 s (both P), disagrees 2 s (Q and P), then robot 2 is off for 2 s (one robot
// on the field agrees with itself) and both run Q for the last second: 7 of 9 s.
TEST_F(MetricsTest, StrategyAgreementIsTheShareOfPlayOnOnePlay) {
  EXPECT_DOUBLE_EQ(metrics_.teams[0].strategy_agreement, 7.0 / 9.0);
  EXPECT_DOUBLE_EQ(metrics_.teams[1].strategy_agreement, 1.0);
  EXPECT_NE(metrics_json(metrics_).find("\"strategy_agreement\": 0.778"), std::string::npos);
}

TEST_F(MetricsTest, TimePerRolePerRobotCountsOnlyTheField) {
  const RobotMetrics& one = metrics_.teams[0].robots[0];
  const RobotMetrics& two = metrics_.teams[0].robots[1];
  EXPECT_DOUBLE_EQ(seconds(one.time_per_role, "A"), 6);
  EXPECT_DOUBLE_EQ(seconds(one.time_per_role, "B"), 3);
  EXPECT_DOUBLE_EQ(one.off_seconds, 0);
  EXPECT_DOUBLE_EQ(seconds(two.time_per_role, "B"), 6);
  EXPECT_DOUBLE_EQ(seconds(two.time_per_role, ""), 1);
  EXPECT_DOUBLE_EQ(two.off_seconds, 2);
  EXPECT_DOUBLE_EQ(two.fallback_seconds, 2);
  EXPECT_DOUBLE_EQ(metrics_.teams[0].fallback_seconds, 2);
}

TEST_F(MetricsTest, TimePerActionPerRole) {
  const auto& table = metrics_.teams[0].time_per_action;
  const auto find = [&](const std::string& role) -> const RoleActions* {
    for (const RoleActions& r : table) {
      if (r.role == role) return &r;
    }
    return nullptr;
  };
  ASSERT_NE(find("A"), nullptr);
  ASSERT_NE(find("B"), nullptr);
  ASSERT_NE(find(""), nullptr);
  EXPECT_DOUBLE_EQ(find("A")->seconds, 6);
  EXPECT_DOUBLE_EQ(seconds(find("A")->actions, "move"), 6);
  EXPECT_DOUBLE_EQ(find("B")->seconds, 9);
  EXPECT_DOUBLE_EQ(seconds(find("B")->actions, "seek"), 6);
  EXPECT_DOUBLE_EQ(seconds(find("B")->actions, "chase"), 3);
  EXPECT_DOUBLE_EQ(seconds(find("B")->actions, "move"), 0);
  EXPECT_DOUBLE_EQ(seconds(find("")->actions, "stand"), 1);
  // Actions in behavior's order: turn, move, dribble, shoot, seek, chase, stand.
  EXPECT_EQ(find("A")->actions[0].name, "turn");
  EXPECT_EQ(find("A")->actions[5].name, "chase");
}

TEST_F(MetricsTest, RoleChangesIntervalsAndOscillations) {
  const TeamMetrics& team = metrics_.teams[0];
  const RobotMetrics& one = team.robots[0];
  const RobotMetrics& two = team.robots[1];
  EXPECT_EQ(one.role_changes, 3);
  EXPECT_EQ(two.role_changes, 1);
  EXPECT_EQ(one.oscillations, 1);
  EXPECT_EQ(two.oscillations, 0);
  ASSERT_EQ(one.between_role_changes.count, 2);
  EXPECT_DOUBLE_EQ(one.between_role_changes.mean, 2.25);
  EXPECT_NEAR(one.between_role_changes.stddev, std::sqrt(2 * 1.25 * 1.25), 1e-12);
  EXPECT_EQ(two.between_role_changes.count, 0);
  EXPECT_EQ(team.role_changes, 4);
  EXPECT_EQ(team.oscillations, 1);
  EXPECT_EQ(team.between_role_changes.count, 2);  // robot 2 has no interval of its own
  EXPECT_DOUBLE_EQ(team.between_role_changes.mean, 2.25);
  EXPECT_DOUBLE_EQ(team.role_switches_per_minute, 24);  // 4 changes in 10 s of match
  EXPECT_EQ(metrics_.teams[1].role_changes, 0);
}

TEST_F(MetricsTest, AWiderWindowCountsTheLateReturnToo) {
  std::string error;
  const auto log = read_match_log(make_log(), error);
  ASSERT_TRUE(log) << error;
  const MatchMetrics wide = compute_metrics(*log, MetricsOptions{4.0});
  EXPECT_EQ(wide.teams[0].robots[0].oscillations, 2);
  EXPECT_DOUBLE_EQ(wide.oscillation_window, 4.0);
}

TEST_F(MetricsTest, LeaderChangesFallbacksAndPlayChanges) {
  EXPECT_EQ(metrics_.teams[0].leader_changes, 2);
  EXPECT_EQ(metrics_.teams[0].fallback_entries, 1);
  EXPECT_EQ(metrics_.teams[0].play_changes, 2);
  EXPECT_EQ(metrics_.teams[1].leader_changes, 0);
  EXPECT_EQ(metrics_.teams[0].network.sent, 42);
}

TEST_F(MetricsTest, JsonNamesTheEmptyRole) {
  const std::string json = metrics_json(metrics_);
  EXPECT_NE(json.find("\"(none)\": 1.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"role_switches_per_minute\": 24.0"), std::string::npos) << json;
  EXPECT_EQ(json.back(), '\n');
}

// A match of two halves with stoppages, states once a second, to hold the papers' definitions:
//   t 0       kickoff                          half 1
//   t 1-4     playing (the play clock 0 -> 4)
//   t 5       goal_scored: a stoppage
//   t 6-7     playing (4 -> 6)
//   t 8-9     half_time
//   t 10      kickoff                          half 2
//   t 11-13   playing (6 -> 9)
//   t 14      full_time
// The middle-size league: robot 1 of each team is the fixed goalkeeper. Team 0's reports play
// Q, team 1's P; team 0's robot 2 runs P and
// changes role A -> B at 4.5 (clock 3.5), B -> A at 7.5 (clock 5.5: 2 s of play, 3 s of match
// time), A -> B at 12 in the second half (clock 7), B -> A at 13.5 (clock 8.5).
std::string make_halves_log() {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(
      testing_support::hand_made_header("midsize", 2, 4.5, "utility", {"P", "Q"}, {"A", "B", "G"}));
  const auto role = [&](double t, const char* from, const char* to) {
    writer.write_event(
        {t, event::RoleChange{0, 2, from == nullptr ? "" : from, to, coord::Reason::Reassigned}});
  };
  const char* const phases[15] = {"kickoff",     "playing", "playing", "playing",   "playing",
                                  "goal_scored", "playing", "playing", "half_time", "half_time",
                                  "kickoff",     "playing", "playing", "playing",   "full_time"};
  for (int t = 0; t <= 14; ++t) {
    StateRecord state;
    state.time = t;
    state.phase = *find_name<referee::GamePhase>(phases[t]);
    state.half = t < 10 ? 1 : 2;
    const bool b = (t >= 5 && t < 8) || t >= 12;  // robot 2 in B (by the second's start)
    for (int team = 0; team < 2; ++team) {
      for (int number = 1; number <= 2; ++number) {
        RobotRecord r;
        r.team = team;
        r.number = number;
        r.play = team == 0 && number == 1 ? "Q" : "P";
        r.role = team == 1 ? "A" : number == 1 ? "G" : b ? "B" : "A";
        r.action = behavior::ActionType::Move;
        state.robots.push_back(r);
      }
    }
    writer.write_state(state);
    if (t == 0) role(0.5, nullptr, "A");  // the first role: no change
    if (t == 4) role(4.5, "A", "B");
    if (t == 7) role(7.5, "B", "A");
    if (t == 12) role(12.0, "A", "B");
    if (t == 13) role(13.5, "B", "A");
  }
  LogEnd end;
  end.time = 14;
  end.finished = true;
  writer.write_end(end);
  return sink.take();
}

MatchMetrics halves_metrics() {
  std::string error;
  const auto log = read_match_log(make_halves_log(), error);
  EXPECT_TRUE(log) << error;
  return log ? compute_metrics(*log) : MatchMetrics{};
}

// Spaan et al.'s Table 3 is the field players' strategy: the fixed goalkeeper's play is not a
// share of the team's.
TEST(MetricsPapersTest, TimePerPlayLeavesTheFixedGoalkeeperOut) {
  const MatchMetrics m = halves_metrics();
  EXPECT_DOUBLE_EQ(m.played_seconds, 9);
  EXPECT_DOUBLE_EQ(seconds(m.teams[0].time_per_play, "P"), 9);
  EXPECT_DOUBLE_EQ(seconds(m.teams[0].time_per_play, "Q"), 0);
  EXPECT_DOUBLE_EQ(seconds(m.teams[1].time_per_play, "P"), 9);
  // The goalkeeper's own time per role is still its own.
  EXPECT_DOUBLE_EQ(seconds(m.teams[0].robots[0].time_per_role, "G"), 9);
}

// Nor is its play a disagreement: team 0's goalkeeper runs Q while its one field player runs P.
TEST(MetricsPapersTest, StrategyAgreementLeavesTheFixedGoalkeeperOut) {
  const MatchMetrics m = halves_metrics();
  EXPECT_DOUBLE_EQ(m.teams[0].strategy_agreement, 1.0);
}

// The time between role changes runs on the play clock and never across the half.
TEST(MetricsPapersTest, TimeBetweenRoleChangesIsPlayingTimeWithinAHalf) {
  const MatchMetrics m = halves_metrics();
  const RobotMetrics& robot = m.teams[0].robots[1];
  EXPECT_EQ(robot.role_changes, 4);
  ASSERT_EQ(robot.between_role_changes.count, 2);           // 7.5 -> 12 crosses the half
  EXPECT_DOUBLE_EQ(robot.between_role_changes.mean, 1.75);  // 2 s and 1.5 s of play
  EXPECT_NEAR(robot.between_role_changes.stddev, std::sqrt(2 * 0.25 * 0.25), 1e-12);
  EXPECT_EQ(m.teams[0].between_role_changes.count, 2);
}

// A reversal is judged on the play clock too: B -> A 3 s of match time but 2 s of play after
// A -> B is one; the share is of the changes that follow a change in the same half.
TEST(MetricsPapersTest, OscillationShareIsOfTheChangesThatFollowAChange) {
  const MatchMetrics m = halves_metrics();
  EXPECT_EQ(m.teams[0].robots[1].oscillations, 2);
  EXPECT_DOUBLE_EQ(m.teams[0].robots[1].oscillation_share, 1.0);
  EXPECT_EQ(m.teams[0].oscillations, 2);
  EXPECT_DOUBLE_EQ(m.teams[0].oscillation_share, 1.0);
  EXPECT_DOUBLE_EQ(m.teams[1].oscillation_share, 0.0);  // no change, no share
  EXPECT_NE(metrics_json(m).find("\"oscillation_share\": 1.0"), std::string::npos);
}

// The first log: robot 1's second change reverses its first within 2 s, its third does not.
TEST_F(MetricsTest, OscillationShareOfTheChangesAfterAChange) {
  EXPECT_DOUBLE_EQ(metrics_.teams[0].robots[0].oscillation_share, 0.5);
  EXPECT_DOUBLE_EQ(metrics_.teams[0].oscillation_share, 0.5);  // robot 2 has no interval
}

// An experiment computes its metrics from the records a MatchRecorder keeps, not from the log's
// text: the same match gives the same records (written the same, so the log's rounding is all
// that differs) and the same metrics, within that rounding.
TEST(MatchRecorderTest, KeepsTheRecordsTheLogWritesAndGivesTheSameMetrics) {
  const MatchConfig config = testing_support::every_fault_config();
  const MatchLog from_text = testing_support::read_log(testing_support::play_to_log(config));
  MatchRecorder recorder;
  {
    Match match(config, recorder);
    match.run();
  }
  const MatchLog& typed = recorder.log();
  ASSERT_EQ(typed.states.size(), from_text.states.size());
  ASSERT_EQ(typed.events.size(), from_text.events.size());
  ASSERT_TRUE(typed.end.has_value());
  StringLogSink rewritten;
  LogWriter writer(rewritten);
  for (const StateRecord& s : typed.states) writer.write_state(s);
  for (const EventRecord& e : typed.events) writer.write_event(e);
  StringLogSink original;
  LogWriter original_writer(original);
  for (const StateRecord& s : from_text.states) original_writer.write_state(s);
  for (const EventRecord& e : from_text.events) original_writer.write_event(e);
  EXPECT_TRUE(rewritten.text() == original.text()) << "the recorder keeps other records";

  const MatchMetrics a = compute_metrics(typed);
  const MatchMetrics b = compute_metrics(from_text);
  EXPECT_EQ(a.score, b.score);
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(a.teams[t].role_changes, b.teams[t].role_changes);
    EXPECT_EQ(a.teams[t].leader_changes, b.teams[t].leader_changes);
    EXPECT_EQ(a.teams[t].oscillations, b.teams[t].oscillations);
    EXPECT_NEAR(a.teams[t].between_role_changes.mean, b.teams[t].between_role_changes.mean, 1e-4);
    EXPECT_NEAR(a.teams[t].fallback_seconds, b.teams[t].fallback_seconds, 1e-3);
  }
}

}  // namespace
}  // namespace huddle::sim::match
