#include "sim/referee/referee.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace huddle::sim::referee {
namespace {

using Eigen::Vector2d;
using physics::kAway;
using physics::kHome;
using physics::MotionCommand;
using physics::PhysicsEventKind;

// Short pauses so tests reach what they check quickly; the rules are the defaults'.
RefereeConfig quick_config() {
  RefereeConfig c;
  c.kickoff_seconds = 0.5;
  c.goal_pause_seconds = 1.0;
  c.halftime_seconds = 1.0;
  c.keep_away_seconds = 1.0;
  return c;
}

// A removal the match's fault script would give the referee at match time `at`.
struct TimedRemoval {
  double at = 0;  // s: given with the step that reaches it
  ScriptedRemoval removal;
};

// A match the test drives as the runner would: it may give commands, place the ball (a scripted
// shot), take robots off as a fault script does, and read everything.
struct Match {
  explicit Match(physics::Profile p, const RefereeConfig& config = quick_config(),
                 std::vector<TimedRemoval> removals = {})
      : profile(std::move(p)), world(profile), referee(world, config), script(std::move(removals)) {
    collect();
  }

  void collect() {
    const auto& events = referee.poll_events();
    log.insert(log.end(), events.begin(), events.end());
  }

  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      // A time falls due at the first step that reaches it, as the match's fault script has it.
      std::vector<ScriptedRemoval> due;
      for (const TimedRemoval& r : script) {
        if (first_step_reaching(r.at, profile.step_seconds) == referee.steps() + 1) {
          due.push_back(r.removal);
        }
      }
      referee.step(due);
      collect();
    }
  }

  // Steps until `done` holds (checked after every step); false if it never did in `max_steps`.
  bool step_until(const std::function<bool()>& done, int max_steps) {
    for (int i = 0; i < max_steps; ++i) {
      step();
      if (done()) return true;
    }
    return false;
  }

  bool step_until_phase(GamePhase phase, int max_steps) {
    return step_until([&] { return referee.state().phase == phase; }, max_steps);
  }

  std::vector<RefereeEvent> events(RefereeEventKind kind) const {
    std::vector<RefereeEvent> out;
    std::copy_if(log.begin(), log.end(), std::back_inserter(out),
                 [kind](const RefereeEvent& e) { return e.kind == kind; });
    return out;
  }

  const RobotStatus& status(RobotId id) const {
    return referee.state()
        .robots[static_cast<std::size_t>(id.team * profile.team_size + id.number - 1)];
  }

  // Puts the ball just in front of robot `id` and arms a kick along `direction`.
  void kick_from(RobotId id, const Vector2d& direction, double speed) {
    const physics::RobotState s = world.robot_state(id);
    const Vector2d facing(std::cos(s.pose.heading), std::sin(s.pose.heading));
    world.place_ball(s.pose.position + facing * (physics::robot_spec(profile, id.number).radius +
                                                 profile.ball.radius + 0.01));
    MotionCommand c;
    c.kick = true;
    c.kick_direction = direction;
    c.kick_speed = speed;
    world.set_command(id, c);
  }

  physics::Profile profile;
  PhysicsWorld world;
  Referee referee;
  std::vector<RefereeEvent> log;
  std::vector<TimedRemoval> script;
};

TEST(RefereeTest, KickoffPutsTeamsInFormationAndTheBallOnTheCentreSpot) {
  for (const physics::Profile& p : {physics::legged_profile(), physics::midsize_profile()}) {
    SCOPED_TRACE(p.name);
    Match m(p);
    EXPECT_EQ(m.referee.state().phase, GamePhase::Kickoff);
    EXPECT_EQ(m.referee.state().kickoff_team, kHome);
    EXPECT_EQ(m.world.ball_state().position, Vector2d::Zero());
    ASSERT_EQ(m.world.robots().size(), static_cast<std::size_t>(2 * p.team_size));
    double nearest_home = 1e9;
    for (RobotId id : m.world.robots()) {
      const Vector2d pos = m.world.robot_state(id).pose.position;
      EXPECT_LT(pos.x() * physics::attack_direction(id.team), 0.0) << "on its own half";
      if (id.team == kAway) {
        EXPECT_GT(pos.norm(), p.field.keep_away_radius) << "outside the centre circle";
      } else {
        nearest_home = std::min(nearest_home, pos.norm());
      }
    }
    EXPECT_LT(nearest_home, p.robot.radius + p.ball.radius + 0.05) << "a kicker at the ball";
    ASSERT_EQ(m.events(RefereeEventKind::Restart).size(), 1U);
    EXPECT_EQ(m.events(RefereeEventKind::Restart)[0].restart, RestartKind::Kickoff);

    const double clock = m.referee.state().half_time_left;
    EXPECT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
    EXPECT_EQ(m.referee.state().half_time_left, clock) << "no clock during the kickoff set-up";
    m.step(10);
    EXPECT_NEAR(m.referee.state().half_time_left, clock - 0.1, 1e-9);
  }
}

TEST(RefereeTest, KickoffKeepsTheOpponentsOutForKeepAwaySeconds) {
  Match m(physics::legged_profile());  // keep-away: 1 s
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  const RobotId rusher{kAway, 2};
  m.world.place_robot(rusher, Pose{Vector2d(0.6, 0.0), std::numbers::pi});
  MotionCommand rush;
  rush.velocity = Vector2d(-1.0, 0.0);  // straight at the ball, which it would reach in 1.1 s
  m.world.set_command(rusher, rush);
  const double R = m.profile.field.keep_away_radius;
  for (int i = 0; i < 95; ++i) {
    m.step();
    EXPECT_GE(m.world.robot_state(rusher).pose.position.norm(), R - 1e-5) << "step " << i;
  }
  EXPECT_EQ(m.world.ball_state().position, Vector2d::Zero());
  m.step(100);  // the keep-away is over: now it may play the ball
  EXPECT_LT(m.world.robot_state(rusher).pose.position.norm(), R);
}

TEST(RefereeTest, GoalIsScoredAndTheConcedingTeamKicksOff) {
  Match m(physics::legged_profile());
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  m.world.place_ball(Vector2d(2.5, 0.1), Vector2d(2.0, 0.0));  // a shot into the away goal
  ASSERT_TRUE(m.step_until_phase(GamePhase::GoalScored, 100));
  const auto goals = m.events(RefereeEventKind::Goal);
  ASSERT_EQ(goals.size(), 1U);
  EXPECT_EQ(goals[0].team, kHome);
  EXPECT_EQ(m.referee.state().score, (std::array<int, 2>{1, 0}));

  const double clock = m.referee.state().half_time_left;
  ASSERT_TRUE(m.step_until_phase(GamePhase::Kickoff, 200));
  EXPECT_EQ(m.referee.state().half_time_left, clock) << "the clock stops after a goal";
  EXPECT_EQ(m.referee.state().kickoff_team, kAway);
  EXPECT_EQ(m.world.ball_state().position, Vector2d::Zero());
  const auto restarts = m.events(RefereeEventKind::Restart);
  ASSERT_EQ(restarts.size(), 2U);
  EXPECT_EQ(restarts[1].restart, RestartKind::Kickoff);
  EXPECT_EQ(restarts[1].team, kAway);
  // The away kicker now stands at the ball, the home team outside the circle.
  EXPECT_LT(m.world.robot_state({kAway, 2}).pose.position.norm(), 0.3);
  EXPECT_GT(m.world.robot_state({kHome, 2}).pose.position.norm(), m.profile.field.keep_away_radius);
  EXPECT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
}

TEST(RefereeTest, BallKickedOverTheTouchlineIsThrownInByTheOtherTeam) {
  Match m(physics::legged_profile());
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  const RobotId kicker{kHome, 3};  // stands at y > 0 in the four-robot formation
  ASSERT_GT(m.world.robot_state(kicker).pose.position.y(), 0.0);
  m.kick_from(kicker, Vector2d(0.3, 1.0), 2.5);
  ASSERT_TRUE(m.step_until([&] { return !m.events(RefereeEventKind::OutOfPlay).empty(); }, 300));
  const RefereeEvent out = m.events(RefereeEventKind::OutOfPlay)[0];
  EXPECT_EQ(out.team, kHome) << "who touched it last";
  EXPECT_DOUBLE_EQ(out.position.y(), 0.5 * m.profile.field.width);
  const RefereeEvent restart = m.events(RefereeEventKind::Restart).back();
  EXPECT_EQ(restart.restart, RestartKind::ThrowIn);
  EXPECT_EQ(restart.team, kAway);
  const Vector2d ball = m.world.ball_state().position;
  EXPECT_NEAR(ball.y(), 0.5 * m.profile.field.width - m.profile.field.restart_inset, 1e-6);
  EXPECT_NEAR(ball.x(), out.position.x(), 1e-6) << "put back where it went out";
  EXPECT_EQ(m.world.ball_state().velocity, Vector2d::Zero());
  EXPECT_EQ(m.referee.state().phase, GamePhase::Playing) << "play goes on";
}

TEST(RefereeTest, GoalLineOutsideTheGoalGivesAGoalKickOrACorner) {
  {
    Match m(physics::legged_profile());
    ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
    m.step(120);  // past the kickoff's keep-away
    // The home attacker shoots wide of the away goal: goal kick for the away team.
    m.world.place_robot({kHome, 3}, Pose{Vector2d(2.0, 1.2), 0.0});
    m.kick_from({kHome, 3}, Vector2d(1.0, 0.0), 2.0);
    ASSERT_TRUE(m.step_until([&] { return !m.events(RefereeEventKind::OutOfPlay).empty(); }, 300));
    const RefereeEvent restart = m.events(RefereeEventKind::Restart).back();
    EXPECT_EQ(restart.restart, RestartKind::GoalKick);
    EXPECT_EQ(restart.team, kAway);
    const auto& f = m.profile.field;
    EXPECT_LT((m.world.ball_state().position -
               Vector2d(0.5 * f.length - f.goal_area_depth, 0.5 * f.goal_area_width))
                  .norm(),
              1e-6);
  }
  {
    Match m(physics::legged_profile());
    ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
    m.step(120);  // past the kickoff's keep-away, which holds the away team off the ball
    // An away defender clears over its own goal line: corner for the home team.
    m.world.place_robot({kAway, 3}, Pose{Vector2d(2.0, -1.2), 0.0});
    m.kick_from({kAway, 3}, Vector2d(1.0, 0.0), 2.0);
    ASSERT_TRUE(m.step_until([&] { return !m.events(RefereeEventKind::OutOfPlay).empty(); }, 300));
    const RefereeEvent restart = m.events(RefereeEventKind::Restart).back();
    EXPECT_EQ(restart.restart, RestartKind::CornerKick);
    EXPECT_EQ(restart.team, kHome);
    const auto& f = m.profile.field;
    EXPECT_LT((m.world.ball_state().position -
               Vector2d(0.5 * f.length - f.restart_inset, -(0.5 * f.width - f.restart_inset)))
                  .norm(),
              1e-6);
  }
}

TEST(RefereeTest, ShotOffThePostIsReportedAndPlayGoesOn) {
  Match m(physics::legged_profile());
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  const auto& f = m.profile.field;
  m.world.place_ball(Vector2d(2.0, 0.5 * f.goal_width + f.post_radius), Vector2d(2.0, 0.0));
  bool post = false;
  for (int i = 0; i < 100 && !post; ++i) {
    m.step();
    for (const PhysicsEvent& e : m.referee.physics_events()) {
      post = post || e.kind == PhysicsEventKind::BallHitPost;
    }
  }
  EXPECT_TRUE(post);
  EXPECT_TRUE(m.events(RefereeEventKind::Goal).empty());
  EXPECT_EQ(m.referee.state().phase, GamePhase::Playing);
}

TEST(RefereeTest, PinnedBallIsDroppedNearbyWithRobotsKeptAway) {
  RefereeConfig config = quick_config();
  config.stall_seconds = 2.0;
  Match m(physics::legged_profile(), config);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  m.step(120);  // past the kickoff's keep-away
  const auto& f = m.profile.field;
  // Two robots squeeze the ball between them near the away goal line, and neither gives way.
  const Vector2d pinned(2.6, 1.2);
  const RobotId home{kHome, 3};
  const RobotId away{kAway, 3};
  m.world.place_ball(pinned);
  m.world.place_robot(home, Pose{pinned - Vector2d(0.25, 0.0), 0.0});
  m.world.place_robot(away, Pose{pinned + Vector2d(0.25, 0.0), std::numbers::pi});
  MotionCommand push;
  push.velocity = Vector2d(1.0, 0.0);
  m.world.set_command(home, push);
  push.velocity = Vector2d(-1.0, 0.0);
  m.world.set_command(away, push);
  m.step(150);
  EXPECT_TRUE(m.events(RefereeEventKind::BallDropped).empty()) << "not yet: 2 s of play";
  EXPECT_LT((m.world.ball_state().position - pinned).norm(), config.stall_radius);
  ASSERT_TRUE(m.step_until([&] { return !m.events(RefereeEventKind::BallDropped).empty(); }, 200));
  // Dropped where it was, moved out of the goal area's depth.
  const Vector2d spot = m.world.ball_state().position;
  EXPECT_NEAR(spot.x(), 0.5 * f.length - f.goal_area_depth, 1e-6);
  EXPECT_NEAR(spot.y(), pinned.y(), 1e-3);
  EXPECT_EQ(m.events(RefereeEventKind::Restart).back().restart, RestartKind::DroppedBall);
  EXPECT_EQ(m.events(RefereeEventKind::Restart).back().team, -1) << "neutral";

  // Everyone is kept away for keep_away_seconds, whoever chases it; then the ball is free.
  const auto chase = [&] {
    for (RobotId id : {home, away}) {
      MotionCommand c;
      c.velocity = m.world.ball_state().position - m.world.robot_state(id).pose.position;
      m.world.set_command(id, c);
    }
  };
  for (int i = 0; i < 95; ++i) {
    chase();
    m.step();
    for (RobotId id : {home, away}) {
      EXPECT_GE((m.world.robot_state(id).pose.position - m.world.ball_state().position).norm(),
                f.keep_away_radius - 1e-5);
    }
  }
  const bool reached = m.step_until(
      [&] {
        chase();
        return (m.world.robot_state(home).pose.position - m.world.ball_state().position).norm() <
               f.keep_away_radius;
      },
      300);
  EXPECT_TRUE(reached);
}

TEST(RefereeTest, IllegalDefenderIsPenalisedAndReturnsAtTheHalfwayLine) {
  RefereeConfig config = quick_config();
  config.penalty_seconds = 2.0;
  config.illegal_defender_seconds = 1.0;
  Match m(physics::legged_profile(), config);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  const RobotId defender{kHome, 2};
  m.world.place_robot(defender, Pose{Vector2d(-2.6, 0.3), 0.0});  // into its own goal area
  ASSERT_TRUE(m.step_until([&] { return !m.status(defender).active; }, 200));
  const auto starts = m.events(RefereeEventKind::PenaltyStart);
  ASSERT_EQ(starts.size(), 1U);
  EXPECT_EQ(starts[0].robot, defender);
  EXPECT_EQ(starts[0].reason, RemovalReason::IllegalDefender);
  EXPECT_NEAR(starts[0].match_time - m.events(RefereeEventKind::Restart)[0].match_time, 0.5 + 1.0,
              0.05);
  EXPECT_TRUE(m.status(defender).penalised);
  EXPECT_NEAR(m.status(defender).penalised_until, starts[0].match_time + 2.0, 1e-9);
  EXPECT_FALSE(m.world.robot_state(defender).active);
  EXPECT_EQ(active_robots(m.referee.state(), kHome), 3);
  EXPECT_TRUE(m.status({kHome, 1}).active) << "the goalkeeper stands there legally";

  ASSERT_TRUE(m.step_until([&] { return m.status(defender).active; }, 300));
  const auto ends = m.events(RefereeEventKind::PenaltyEnd);
  ASSERT_EQ(ends.size(), 1U);
  EXPECT_NEAR(ends[0].match_time - starts[0].match_time, 2.0, 1e-9);
  const physics::RobotState back = m.world.robot_state(defender);
  EXPECT_TRUE(back.active);
  EXPECT_LT(back.pose.position.x(), 0.0) << "its own half";
  EXPECT_GT(back.pose.position.x(), -0.5);
  EXPECT_NEAR(std::abs(back.pose.position.y()),
              0.5 * m.profile.field.width - m.profile.robot.radius, 1e-6);
}

TEST(RefereeTest, FixedGoalkeeperMayStayButAFieldPlayerMayNot) {
  RefereeConfig config = quick_config();
  config.illegal_defender_seconds = 1.0;
  Match m(physics::midsize_profile(), config);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  // The field player gets there first; the goalkeeper robot is still exempt, the player is not.
  m.world.place_robot({kAway, 3}, Pose{Vector2d(5.6, 0.5), 0.0});
  m.step(300);
  EXPECT_TRUE(m.status({kAway, 1}).active);
  EXPECT_FALSE(m.status({kAway, 3}).active);
  ASSERT_EQ(m.events(RefereeEventKind::PenaltyStart).size(), 1U);
  EXPECT_EQ(m.events(RefereeEventKind::PenaltyStart)[0].robot, (RobotId{kAway, 3}));
}

TEST(RefereeTest, ScriptedCrashTakesARobotOffForGood) {
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 3.0;
  Match m(p, quick_config(),
          {{1.0, {RobotId{kAway, 3}, 0.0, true}}, {1.5, {RobotId{kHome, 4}, 1.0, false}}});
  ASSERT_TRUE(m.step_until_phase(GamePhase::FullTime, 2000));
  const auto crashes = m.events(RefereeEventKind::Crash);
  ASSERT_EQ(crashes.size(), 1U);
  EXPECT_EQ(crashes[0].robot, (RobotId{kAway, 3}));
  EXPECT_NEAR(crashes[0].match_time, 1.0, 1e-9);
  EXPECT_TRUE(m.status({kAway, 3}).crashed);
  EXPECT_FALSE(m.status({kAway, 3}).active) << "never back, not even after halftime";
  EXPECT_FALSE(m.world.robot_state({kAway, 3}).active);
  EXPECT_TRUE(m.status({kHome, 4}).active) << "a timed removal ends";
  EXPECT_EQ(m.events(RefereeEventKind::PenaltyStart).size(), 1U);
  EXPECT_EQ(m.events(RefereeEventKind::PenaltyEnd).size(), 1U);
  EXPECT_EQ(active_robots(m.referee.state(), kAway), 3);
}

TEST(RefereeTest, ARequestedCrashTakesTheRobotOffAtOnce) {
  Match m(physics::legged_profile(), quick_config());
  m.step(80);
  m.referee.crash_robot({kHome, 1});  // the match resolved "the leader crashes" to robot 1
  m.collect();
  ASSERT_EQ(m.events(RefereeEventKind::Crash).size(), 1U);
  EXPECT_EQ(m.events(RefereeEventKind::Crash)[0].reason, RemovalReason::Requested);
  EXPECT_NEAR(m.events(RefereeEventKind::Crash)[0].match_time, 0.8, 1e-9);
  EXPECT_TRUE(m.status({kHome, 1}).crashed);
  EXPECT_THROW(m.referee.step(std::vector<ScriptedRemoval>{{RobotId{kAway, 9}, 1.0, false}}),
               std::invalid_argument);
}

TEST(RefereeTest, HalftimeComesAtHalfSecondsAndTheGameEndsAfterTwoHalves) {
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 4.0;
  Match m(p);
  const double dt = p.step_seconds;
  ASSERT_TRUE(m.step_until_phase(GamePhase::HalfTime, 2000));
  EXPECT_EQ(m.referee.state().half, 1);
  EXPECT_EQ(m.referee.state().half_time_left, 0.0);
  EXPECT_NEAR(m.referee.state().game_time_left, 4.0, 1e-9);
  // 0.5 s of kickoff set-up, then 4 s of play.
  EXPECT_NEAR(m.events(RefereeEventKind::HalfTime)[0].match_time, 4.5, dt / 2);

  ASSERT_TRUE(m.step_until_phase(GamePhase::Kickoff, 200));
  EXPECT_EQ(m.referee.state().half, 2);
  EXPECT_EQ(m.referee.state().kickoff_team, kAway) << "the other team kicks off the second half";
  EXPECT_NEAR(m.referee.state().half_time_left, 4.0, 1e-9);
  EXPECT_EQ(m.events(RefereeEventKind::SecondHalf).size(), 1U);
  // Teams keep their ends.
  EXPECT_LT(m.world.robot_state({kHome, 1}).pose.position.x(), 0.0);

  ASSERT_TRUE(m.step_until_phase(GamePhase::FullTime, 2000));
  EXPECT_TRUE(m.referee.finished());
  EXPECT_EQ(m.referee.state().game_time_left, 0.0);
  EXPECT_EQ(m.events(RefereeEventKind::FullTime).size(), 1U);
  // Kickoff 0.5 + half 4 + halftime 1 + kickoff 0.5 + half 4.
  const double end = m.referee.match_time();
  EXPECT_NEAR(end, 10.0, dt / 2);
  const std::int64_t physics_steps = m.world.steps();
  EXPECT_EQ(physics_steps, 800) << "physics steps only while the ball is in play";
  m.step(50);
  EXPECT_EQ(m.referee.match_time(), end) << "nothing happens after full time";
  EXPECT_EQ(m.world.steps(), physics_steps);
}

TEST(RefereeTest, PenaltiesEndAtHalftime) {
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 3.0;
  Match m(p, quick_config(), {{2.0, {RobotId{kHome, 2}, 100.0, false}}});
  ASSERT_TRUE(m.step_until_phase(GamePhase::HalfTime, 2000));
  EXPECT_TRUE(m.status({kHome, 2}).active);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Kickoff, 200));
  EXPECT_LT(
      (m.world.robot_state({kHome, 2}).pose.position - kickoff_pose(p, {kHome, 2}, kAway).position)
          .norm(),
      1e-6);
}

TEST(RefereeTest, OneTimeoutPerTeamPerGameAndTheClockStopsDuringIt) {
  RefereeConfig config = quick_config();
  config.timeout_max_seconds = 2.0;
  Match m(physics::legged_profile(), config);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 100));
  m.step(20);
  m.world.place_ball(Vector2d(-1.0, -1.0), Vector2d(0.5, 0.2));  // rolling when play stops
  m.step();
  const RequestResult home = m.referee.request_timeout(kHome);
  EXPECT_TRUE(home.accepted);
  EXPECT_TRUE(home.reason.empty());
  EXPECT_EQ(m.referee.state().phase, GamePhase::Timeout);
  EXPECT_EQ(m.referee.state().timeout_team, kHome);
  const double clock = m.referee.state().half_time_left;
  const Vector2d ball = m.world.ball_state().position;
  m.step(100);
  EXPECT_EQ(m.referee.state().half_time_left, clock) << "the clock stops";
  EXPECT_EQ(m.world.ball_state().position, ball) << "and so does play";

  const RequestResult during = m.referee.request_timeout(kAway);
  EXPECT_FALSE(during.accepted);
  EXPECT_FALSE(during.reason.empty());
  EXPECT_FALSE(m.referee.resume(kAway).accepted) << "only the caller ends its timeout";
  EXPECT_TRUE(m.referee.resume(kHome).accepted);
  EXPECT_EQ(m.referee.state().phase, GamePhase::Playing);
  m.step(10);
  EXPECT_NEAR(m.referee.state().half_time_left, clock - 0.1, 1e-9);
  EXPECT_NE(m.world.ball_state().position, ball) << "play goes on where it stopped";

  const RequestResult again = m.referee.request_timeout(kHome);
  EXPECT_FALSE(again.accepted) << "one per game";
  EXPECT_NE(again.reason.find("already used"), std::string::npos) << again.reason;
  EXPECT_TRUE(m.referee.state().timeout_used[kHome]);

  // The away team's timeout runs out by itself after timeout_max_seconds.
  EXPECT_TRUE(m.referee.request_timeout(kAway).accepted);
  ASSERT_TRUE(m.step_until_phase(GamePhase::Playing, 300));
  const auto starts = m.events(RefereeEventKind::TimeoutStart);
  const auto ends = m.events(RefereeEventKind::TimeoutEnd);
  ASSERT_EQ(starts.size(), 2U);
  ASSERT_EQ(ends.size(), 2U);
  EXPECT_EQ(ends[1].team, kAway);
  EXPECT_NEAR(ends[1].match_time - starts[1].match_time, 2.0, 1e-9);
  EXPECT_FALSE(m.referee.request_timeout(kAway).accepted);
}

TEST(RefereeTest, TimeoutsAreRefusedAtHalftimeAndFullTime) {
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 1.0;
  Match m(p);
  ASSERT_TRUE(m.step_until_phase(GamePhase::HalfTime, 500));
  EXPECT_FALSE(m.referee.request_timeout(kHome).accepted);
  ASSERT_TRUE(m.step_until_phase(GamePhase::FullTime, 1000));
  const RequestResult late = m.referee.request_timeout(kAway);
  EXPECT_FALSE(late.accepted);
  EXPECT_EQ(late.reason, "the game is over");
  EXPECT_FALSE(m.referee.state().timeout_used[kHome]);
  EXPECT_FALSE(m.referee.request_timeout(7).accepted);
}

// A whole (short) match with random penalties and crashes: the same seed gives the same match,
// another seed another one.
std::vector<RefereeEvent> random_match(std::uint64_t seed) {
  RefereeConfig config = quick_config();
  config.seed = seed;
  config.random_penalty_rate = 6.0;  // per robot-minute: several in a few seconds
  config.random_crash_rate = 1.0;
  config.penalty_seconds = 1.0;
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 5.0;
  Match m(p, config);
  while (!m.referee.finished()) {
    const Vector2d ball = m.world.ball_state().position;
    for (RobotId id : m.world.robots()) {
      MotionCommand c;
      c.velocity = ball - m.world.robot_state(id).pose.position;
      c.heading = std::atan2(c.velocity.y(), c.velocity.x());
      c.kick = true;
      c.kick_direction = Vector2d(physics::attack_direction(id.team), 0.0);
      c.kick_speed = 3.0;
      if (m.world.robot_state(id).active) m.world.set_command(id, c);
    }
    m.step();
  }
  return m.log;
}

bool same_events(const std::vector<RefereeEvent>& a, const std::vector<RefereeEvent>& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(),
                    [](const RefereeEvent& x, const RefereeEvent& y) {
                      return x.kind == y.kind && x.match_time == y.match_time && x.team == y.team &&
                             x.robot == y.robot && x.position == y.position && x.until == y.until;
                    });
}

TEST(RefereeTest, RandomPenaltiesAndCrashesFollowTheSeed) {
  const auto a = random_match(7);
  const auto b = random_match(7);
  const auto c = random_match(8);
  const auto count = [](const std::vector<RefereeEvent>& log, RefereeEventKind kind) {
    return std::count_if(log.begin(), log.end(),
                         [kind](const RefereeEvent& e) { return e.kind == kind; });
  };
  EXPECT_GT(count(a, RefereeEventKind::PenaltyStart), 2);
  EXPECT_GT(count(a, RefereeEventKind::PenaltyEnd), 0);
  EXPECT_TRUE(same_events(a, b)) << "same seed, same match";
  EXPECT_FALSE(same_events(a, c)) << "another seed, another match";
}

TEST(RefereeTest, NoRandomRemovalsByDefault) {
  physics::Profile p = physics::legged_profile();
  p.half_seconds = 3.0;
  Match m(p);
  ASSERT_TRUE(m.step_until_phase(GamePhase::FullTime, 2000));
  EXPECT_TRUE(m.events(RefereeEventKind::PenaltyStart).empty());
  EXPECT_TRUE(m.events(RefereeEventKind::Crash).empty());
}

TEST(RefereeTest, KickoffFormationsFitEveryTeamSize) {
  for (physics::Profile p : {physics::legged_profile(), physics::midsize_profile()}) {
    for (int n = 1; n <= kMaxTeamSize; ++n) {
      p.team_size = n;
      for (int kicking : {kHome, kAway}) {
        std::vector<Pose> poses;
        for (int team : {kHome, kAway}) {
          for (int number = 1; number <= n; ++number) {
            const Pose pose = kickoff_pose(p, {team, number}, kicking);
            SCOPED_TRACE(p.name + " size " + std::to_string(n) + " robot " + std::to_string(team) +
                         "/" + std::to_string(number));
            EXPECT_LE(std::abs(pose.position.x()), 0.5 * p.field.length);
            EXPECT_LE(std::abs(pose.position.y()), 0.5 * p.field.width);
            EXPECT_LT(pose.position.x() * physics::attack_direction(team), 0.0);
            if (team != kicking) {
              EXPECT_GT(pose.position.norm(), p.field.keep_away_radius);
            }
            for (const Pose& other : poses) {
              EXPECT_GT((other.position - pose.position).norm(), 2 * p.robot.radius);
            }
            poses.push_back(pose);
          }
        }
      }
    }
    p.team_size = kMaxTeamSize + 1;
    EXPECT_THROW(kickoff_pose(p, {kHome, 1}, kHome), std::invalid_argument);
  }
}

TEST(RefereeTest, RefusesAWorldThatAlreadyHasRobots) {
  PhysicsWorld world(physics::legged_profile());
  world.add_robot({kHome, 1}, Pose{});
  EXPECT_THROW(Referee(world, quick_config()), std::invalid_argument);
}

// A trial without opponents: only the home team's robots, in play at the first step, no half
// ending it (halves of 1 s), the time limit ending it at its step with one trial_end.
TEST(RefereeTrialTest, ATrialWithoutOpponentsPlaysTheHomeTeamAloneUntilItsTimeLimit) {
  physics::Profile profile = physics::legged_profile();
  profile.half_seconds = 1.0;
  PhysicsWorld world(profile);
  TrialSetup trial;
  trial.start = {{2, Pose{Vector2d(-1.0, 0.5), 0.3}}};
  trial.ball = Vector2d(-1.65, 0.6);
  trial.time_limit = 1.5;
  Referee referee(world, quick_config(), trial);
  EXPECT_EQ(referee.fielded(kHome), profile.team_size);
  EXPECT_EQ(referee.fielded(kAway), 0);
  EXPECT_EQ(world.robots().size(), static_cast<std::size_t>(profile.team_size));
  EXPECT_EQ(referee.state().robots.size(), static_cast<std::size_t>(profile.team_size));
  EXPECT_EQ(referee.state().phase, GamePhase::Playing);
  // Box2D keeps positions in floats.
  EXPECT_LT((world.robot_state({kHome, 2}).pose.position - Vector2d(-1.0, 0.5)).norm(), 1e-6);
  EXPECT_LT((world.ball_state().position - Vector2d(-1.65, 0.6)).norm(), 1e-6);
  EXPECT_THROW(referee.crash_robot({kAway, 1}), std::invalid_argument);

  std::vector<RefereeEvent> events;
  while (!referee.finished()) {
    referee.step();
    const auto& polled = referee.poll_events();
    events.insert(events.end(), polled.begin(), polled.end());
  }
  EXPECT_EQ(referee.steps(), 150);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, RefereeEventKind::TrialEnd);
  EXPECT_EQ(events[0].ending, TrialEndingKind::TimeLimit);
  ASSERT_TRUE(referee.trial_ending().has_value());
  EXPECT_EQ(referee.trial_ending()->kind, TrialEndingKind::TimeLimit);
  EXPECT_DOUBLE_EQ(referee.trial_ending()->time, 1.5);
  EXPECT_EQ(referee.state().phase, GamePhase::FullTime);
}

TEST(RefereeTrialTest, ABadTrialIsRefused) {
  const physics::Profile profile = physics::legged_profile();
  const auto refused = [&](TrialSetup trial) {
    PhysicsWorld world(profile);
    EXPECT_THROW(Referee(world, quick_config(), trial), std::invalid_argument);
  };
  TrialSetup no_time;
  no_time.time_limit = 0;
  refused(no_time);
  TrialSetup off_field;
  off_field.ball = Vector2d(3.5, 0);
  refused(off_field);
  TrialSetup no_robot;
  no_robot.start = {{profile.team_size + 1, Pose{}}};
  refused(no_robot);
}

}  // namespace
}  // namespace huddle::sim::referee
