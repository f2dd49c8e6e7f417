// The referee in a real match, as its log tells it: one seeded match of the example playbooks
// with a scripted penalty and a leader crash, played once and read back through the typed
// records. Each rule of referee.h is checked where the match applies it: the restart after each
// way the ball leaves play, the return after a penalty, a crash for good, the halves and the
// score the state carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "sim/physics/profile.h"
#include "tests/sim/match/match_test_support.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;
using referee::GamePhase;
using referee::RemovalReason;
using referee::RestartKind;

// The match: the legged example playbook against the greedy baseline, two halves of kHalf
// seconds of play. Home's number 2 is penalised at kPenaltyAt for kPenaltySeconds (both in the
// first half, which halftime would cut short); "the leader" of the away team crashes at
// kLeaderCrashAt. Seed 6 gives a goal, a throw-in, a goal kick and a corner (the tests fail if
// another seed, or a change of the rules or the agents, loses one).
constexpr std::uint64_t kSeed = 6;
constexpr double kHalf = 60;
constexpr double kPenaltyAt = 10;
constexpr double kPenaltySeconds = 8;
constexpr double kLeaderCrashAt = 30;

// The match's log, played on first use.
const MatchLog& log() {
  static const MatchLog played = [] {
    MatchConfig config =
        short_config("cmpack_legged.play", "greedy_baseline.play", kHalf, "legged");
    config.seed = kSeed;
    config.faults.robot_faults.push_back(
        {physics::RobotId{physics::kHome, 2}, kPenaltyAt, kPenaltySeconds, false});
    config.faults.leader_crashes.push_back({physics::kAway, kLeaderCrashAt});
    return read_log(play_to_log(std::move(config)));
  }();
  return played;
}

const physics::FieldSpec& field() { return physics::find_profile("legged")->field; }

// The first event of kind Event at or after `time`.
template <class Event>
std::optional<Timed<Event>> next_after(double time) {
  for (const EventRecord& e : log().events) {
    if (e.time < time - 1e-9) continue;
    if (const Event* found = e.as<Event>()) return Timed<Event>{*found, e.time};
  }
  return std::nullopt;
}

// The first state record after `time`.
const StateRecord& state_after(double time) {
  for (const StateRecord& s : log().states) {
    if (s.time > time + 1e-9) return s;
  }
  return log().states.back();
}

const RobotRecord& robot(const StateRecord& state, int team, int number) {
  for (const RobotRecord& r : state.robots) {
    if (r.team == team && r.number == number) return r;
  }
  ADD_FAILURE() << "no robot " << team << ":" << number;
  return state.robots.front();
}

// The side of the field whose goal `team` defends: home defends negative x.
double own_goal_side(int team) { return team == physics::kHome ? -1.0 : 1.0; }

void expect_each_goal_counts_in_the_score_and_the_team_that_conceded_kicks_off() {
  const auto goals = events_of<event::Goal>(log());
  ASSERT_FALSE(goals.empty()) << "seed " << kSeed << " should score";
  std::array<int, 2> score = {0, 0};
  for (const auto& goal : goals) {
    ++score[static_cast<std::size_t>(goal.team)];
    EXPECT_EQ(goal.score, score) << "goal at " << goal.time;
    // The ball crossed the goal line of the team that conceded.
    EXPECT_NEAR(goal.position.x, -own_goal_side(goal.team) * 0.5 * field().length, 0.05);
    const StateRecord& after = state_after(goal.time);
    EXPECT_EQ(after.score, score) << "the state after the goal at " << goal.time;
    EXPECT_EQ(after.phase, GamePhase::GoalScored);
    const auto restart = next_after<event::Restart>(goal.time);
    ASSERT_TRUE(restart.has_value());
    EXPECT_EQ(restart->restart, RestartKind::Kickoff) << "after the goal at " << goal.time;
    EXPECT_EQ(restart->team, 1 - goal.team) << "after the goal at " << goal.time;
    EXPECT_NEAR(restart->time - goal.time, referee::default_referee_config().goal_pause_seconds,
                0.011);
  }
  EXPECT_EQ(log().states.back().score, score);
  ASSERT_TRUE(log().end);
  EXPECT_EQ(log().end->score, score);
}

// referee.h's ball-out rules: over a touchline a throw-in for the team that did not touch it
// last; over a goal line a goal kick for the defenders if the attackers touched it last (or
// nobody did), a corner for the attackers if the defenders did; each from its spot.
void expect_ball_out_of_play_is_restarted_by_the_team_and_from_the_spot_the_rules_say() {
  const physics::FieldSpec& f = field();
  const double inset_x = 0.5 * f.length - f.restart_inset;
  const double inset_y = 0.5 * f.width - f.restart_inset;
  int throw_ins = 0;
  int goal_kicks = 0;
  int corners = 0;
  for (const auto& out : events_of<event::OutOfPlay>(log())) {
    const std::string when = "out of play at " + std::to_string(out.time);
    const auto restart = next_after<event::Restart>(out.time);
    ASSERT_TRUE(restart.has_value()) << when;
    EXPECT_DOUBLE_EQ(restart->time, out.time) << when;
    const double sy = out.position.y < 0 ? -1.0 : 1.0;
    if (std::abs(std::abs(out.position.y) - 0.5 * f.width) < 0.05) {
      ++throw_ins;
      EXPECT_EQ(restart->restart, RestartKind::ThrowIn) << when;
      const std::optional<int> taker =
          out.last_touch ? std::optional<int>(1 - *out.last_touch) : std::nullopt;
      EXPECT_EQ(restart->team, taker) << when;
      EXPECT_NEAR(restart->position.x, std::clamp(out.position.x, -inset_x, inset_x), 1e-3) << when;
      EXPECT_NEAR(restart->position.y, sy * inset_y, 1e-3) << when;
      continue;
    }
    ASSERT_NEAR(std::abs(out.position.x), 0.5 * f.length, 0.05) << when << ": on no line";
    const double gx = out.position.x < 0 ? -1.0 : 1.0;
    const int defender = gx < 0 ? physics::kHome : physics::kAway;
    if (out.last_touch == defender) {
      ++corners;
      EXPECT_EQ(restart->restart, RestartKind::CornerKick) << when;
      EXPECT_EQ(restart->team, 1 - defender) << when;
      EXPECT_NEAR(restart->position.x, gx * inset_x, 1e-3) << when;
      EXPECT_NEAR(restart->position.y, sy * inset_y, 1e-3) << when;
    } else {
      ++goal_kicks;
      EXPECT_EQ(restart->restart, RestartKind::GoalKick) << when;
      EXPECT_EQ(restart->team, defender) << when;
      EXPECT_NEAR(restart->position.x, gx * (0.5 * f.length - f.goal_area_depth), 1e-3) << when;
      EXPECT_NEAR(restart->position.y, sy * 0.5 * f.goal_area_width, 1e-3) << when;
    }
  }
  EXPECT_GT(throw_ins, 0) << "seed " << kSeed << " should put the ball over a touchline";
  EXPECT_GT(goal_kicks, 0) << "seed " << kSeed << " should give a goal kick";
  EXPECT_GT(corners, 0) << "seed " << kSeed << " should give a corner";
}

// A ball that stays on one spot for stall_seconds of play is dropped there, inside the lines and
// out of the goal areas, for nobody in particular. The long match has no stalled ball, so this
// one plays a match of its own with a short stall_seconds, for its first 20 s.
TEST(RefereeStallTest, AStalledBallIsDroppedWhereItStoodForNobody) {
  MatchConfig config = short_config("cmpack_legged.play", "clockwork_orange_2001.play", 40);
  config.seed = 2;
  config.referee.stall_seconds = 4;
  const MatchLog log = read_log(play_to_log(std::move(config), 20));
  const physics::FieldSpec& f = physics::find_profile("legged")->field;
  const auto drops = events_of<event::BallDropped>(log);
  ASSERT_FALSE(drops.empty()) << "seed 2 should stall the ball";
  for (const auto& drop : drops) {
    const auto restart = std::find_if(log.events.begin(), log.events.end(), [&](const auto& e) {
      return e.time >= drop.time && e.template as<event::Restart>() != nullptr;
    });
    ASSERT_NE(restart, log.events.end());
    const auto& dropped = *restart->template as<event::Restart>();
    EXPECT_DOUBLE_EQ(restart->time, drop.time);
    EXPECT_EQ(dropped.restart, RestartKind::DroppedBall);
    EXPECT_EQ(dropped.team, std::nullopt);
    const double max_x = 0.5 * f.length - f.goal_area_depth;
    const double max_y = 0.5 * f.width - f.restart_inset;
    EXPECT_NEAR(dropped.position.x, std::clamp(drop.position.x, -max_x, max_x), 1e-3);
    EXPECT_NEAR(dropped.position.y, std::clamp(drop.position.y, -max_y, max_y), 1e-3);
    // Stalled: the ball stood within stall_radius of one spot for those 4 s, so any two of its
    // positions then are at most twice that apart.
    const StateRecord& earlier = state_at(log, drop.time - 3.9);
    EXPECT_LE(std::hypot(earlier.ball.x - drop.position.x, earlier.ball.y - drop.position.y),
              2 * referee::default_referee_config().stall_radius)
        << "drop at " << drop.time;
  }
}

// The scripted penalty: off at its time for its seconds of match time, then back on its own
// half beside the halfway line, by the touchline.
void expect_a_penalised_robot_is_off_for_its_seconds_and_returns_on_its_own_half() {
  std::vector<Timed<event::Penalty>> penalties;
  for (const auto& p : events_of<event::Penalty>(log())) {
    if (p.reason == RemovalReason::Scripted) penalties.push_back(p);
  }
  ASSERT_EQ(penalties.size(), 1u);
  const auto& penalty = penalties[0];
  EXPECT_EQ(penalty.team, physics::kHome);
  EXPECT_EQ(penalty.number, 2);
  EXPECT_NEAR(penalty.time, kPenaltyAt, 0.011);
  EXPECT_NEAR(penalty.until, penalty.time + kPenaltySeconds, 1e-6);

  const auto back = next_after<event::Return>(penalty.time);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->team, physics::kHome);
  EXPECT_EQ(back->number, 2);
  EXPECT_NEAR(back->time, penalty.until, 0.011);
  EXPECT_LE(back->position.x, 0.0) << "on its own half";
  EXPECT_GT(back->position.x, -1.0) << "beside the halfway line";
  EXPECT_GT(std::abs(back->position.y), 0.5 * field().width - 0.5) << "by a touchline";
  const Point ball = state_at(log(), back->time).ball;
  if (std::abs(ball.y) > 0.3) {
    EXPECT_LT(ball.y * back->position.y, 0) << "the touchline farther from the ball";
  }
  // The state written in the tick of a removal or return may show either side of it; the
  // robot's agent drops its role at its next decision, a camera frame later at most.
  for (const StateRecord& s : log().states) {
    if (std::abs(s.time - penalty.time) < 1e-6 || std::abs(s.time - back->time) < 1e-6) continue;
    const RobotRecord& r = robot(s, physics::kHome, 2);
    const bool off = s.time > penalty.time && s.time < back->time;
    EXPECT_EQ(r.active, !off) << "at " << s.time;
    EXPECT_EQ(r.penalised, off) << "at " << s.time;
    if (off && s.time > penalty.time + 0.15) {
      EXPECT_EQ(r.role, "") << "a robot off the field holds no role, at " << s.time;
    }
  }
}

// "The leader crashes" under the greedy scheme, where nobody leads: the lowest-numbered robot
// on the field, and it never comes back.
void expect_the_crashed_leader_leaves_for_good() {
  const auto crashes = events_of<event::LeaderCrash>(log());
  ASSERT_EQ(crashes.size(), 1u);
  const auto& leader = crashes[0];
  EXPECT_EQ(leader.team, physics::kAway);
  EXPECT_NEAR(leader.time, kLeaderCrashAt, 0.011);
  ASSERT_TRUE(leader.number.has_value());
  EXPECT_EQ(leader.rule, CrashRule::LowestActive);
  const StateRecord& before = state_at(log(), leader.time - 0.05);
  EXPECT_EQ(before.teams[1].leader, std::nullopt) << "a greedy team has no leader";
  int lowest = 0;
  for (const RobotRecord& r : before.robots) {
    if (r.team == physics::kAway && r.active && lowest == 0) lowest = r.number;
  }
  EXPECT_EQ(*leader.number, lowest);

  const auto crash = next_after<event::Crash>(leader.time);
  ASSERT_TRUE(crash.has_value());
  EXPECT_DOUBLE_EQ(crash->time, leader.time);
  EXPECT_EQ(crash->team, physics::kAway);
  EXPECT_EQ(crash->number, *leader.number);
  EXPECT_EQ(crash->reason, RemovalReason::Requested);
  for (const auto& back : events_of<event::Return>(log())) {
    EXPECT_FALSE(back.team == physics::kAway && back.number == *leader.number) << back.time;
  }
  for (const StateRecord& s : log().states) {
    if (std::abs(s.time - leader.time) < 1e-6) continue;  // either side of it, as above
    const RobotRecord& r = robot(s, physics::kAway, *leader.number);
    const bool gone = s.time > leader.time;
    EXPECT_EQ(r.active, !gone) << "at " << s.time;
    EXPECT_EQ(r.crashed, gone) << "at " << s.time;
  }
}

// Halftime after kHalf seconds of play; the second half kicks off after the break, by the team
// that did not kick off the first, with both teams at the ends they defended; full time after
// as much play again.
void expect_the_second_half_is_kicked_off_by_the_other_team_at_the_same_ends() {
  const auto halftimes = events_of<event::HalfTime>(log());
  const auto second_halves = events_of<event::SecondHalf>(log());
  const auto full_times = events_of<event::FullTime>(log());
  ASSERT_EQ(halftimes.size(), 1u);
  ASSERT_EQ(second_halves.size(), 1u);
  ASSERT_EQ(full_times.size(), 1u);
  const double halftime = halftimes[0].time;
  const double second_half = second_halves[0].time;

  const auto first_kickoff = next_after<event::Restart>(0);
  ASSERT_TRUE(first_kickoff.has_value());
  EXPECT_EQ(first_kickoff->restart, RestartKind::Kickoff);
  EXPECT_EQ(first_kickoff->team, physics::kHome);

  const StateRecord& at_halftime = state_after(halftime);
  EXPECT_EQ(at_halftime.phase, GamePhase::HalfTime);
  EXPECT_EQ(at_halftime.half, 1);
  EXPECT_NEAR(at_halftime.half_left, 0, 1e-6);
  EXPECT_NEAR(at_halftime.game_left, kHalf, 0.011);
  EXPECT_NEAR(second_half - halftime, 1.0, 0.011) << "short_config's one-second halftime";

  const auto kickoff = next_after<event::Restart>(second_half);
  ASSERT_TRUE(kickoff.has_value());
  EXPECT_DOUBLE_EQ(kickoff->time, second_half);
  EXPECT_EQ(kickoff->restart, RestartKind::Kickoff);
  EXPECT_EQ(kickoff->team, physics::kAway);
  const StateRecord& formation = state_after(second_half);
  EXPECT_EQ(formation.half, 2);
  EXPECT_EQ(formation.phase, GamePhase::Kickoff);
  EXPECT_NEAR(formation.half_left, kHalf, 1e-6);
  for (const RobotRecord& r : formation.robots) {
    if (!r.active) continue;
    EXPECT_GT(own_goal_side(r.team) * r.pose.x, 0.0)
        << "team " << r.team << " robot " << r.number << " is not on its own half";
    EXPECT_FALSE(r.penalised) << "halftime ends every penalty";
  }

  EXPECT_GT(full_times[0].time, second_half + kHalf);
  const StateRecord& last = log().states.back();
  EXPECT_EQ(last.phase, GamePhase::FullTime);
  EXPECT_NEAR(last.game_left, 0, 1e-6);
  ASSERT_TRUE(log().end);
  EXPECT_TRUE(log().end->finished);
  EXPECT_EQ(log().events.back().kind(), EventKind::FullTime);
}

// One test, so that the match is played once: ctest runs each test in a process of its own.
TEST(RefereeMatchTest, TheMatchFollowsEveryRuleTheRefereeHas) {
  expect_each_goal_counts_in_the_score_and_the_team_that_conceded_kicks_off();
  expect_ball_out_of_play_is_restarted_by_the_team_and_from_the_spot_the_rules_say();
  expect_a_penalised_robot_is_off_for_its_seconds_and_returns_on_its_own_half();
  expect_the_crashed_leader_leaves_for_good();
  expect_the_second_half_is_kicked_off_by_the_other_team_at_the_same_ends();
}

}  // namespace
}  // namespace huddle::sim::match
