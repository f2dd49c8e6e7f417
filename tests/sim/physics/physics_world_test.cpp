#include "sim/physics/physics_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace huddle::sim::physics {
namespace {

using Eigen::Vector2d;

// Steps `n` times and returns every event, in order.
std::vector<PhysicsEvent> run(PhysicsWorld& world, int n) {
  std::vector<PhysicsEvent> all;
  for (int i = 0; i < n; ++i) {
    world.step();
    const auto& events = world.poll_events();
    all.insert(all.end(), events.begin(), events.end());
  }
  return all;
}

std::vector<PhysicsEvent> of_kind(const std::vector<PhysicsEvent>& events, PhysicsEventKind kind) {
  std::vector<PhysicsEvent> out;
  std::copy_if(events.begin(), events.end(), std::back_inserter(out),
               [kind](const PhysicsEvent& e) { return e.kind == kind; });
  return out;
}

// The gap between a robot's front and the ball's back for a ball placed straight ahead.
Vector2d ball_in_front(const Profile& p, const Pose& robot, double gap) {
  const double d = p.robot.radius + p.ball.radius + gap;
  return robot.position + d * Vector2d(std::cos(robot.heading), std::sin(robot.heading));
}

TEST(PhysicsWorldTest, RobotPositionIsTheStatesPosition) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.add_robot({kAway, 2}, Pose{Vector2d(0.7, -0.3), 1.0});
  MotionCommand c;
  c.velocity = Vector2d(-0.2, 0.1);
  world.set_command({kAway, 2}, c);
  for (int i = 0; i < 30; ++i) world.step();
  EXPECT_EQ(world.robot_position({kAway, 2}), world.robot_state({kAway, 2}).pose.position);
  EXPECT_NE(world.robot_position({kAway, 2}), Vector2d(0.7, -0.3));
  EXPECT_THROW(world.robot_position({kHome, 1}), std::out_of_range);
}

TEST(PhysicsWorldTest, KickedBallTravelsSlowsAndStops) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const Pose kicker{Vector2d(-2.0, 0.0), 0.0};
  world.add_robot({kHome, 1}, kicker);
  world.place_ball(ball_in_front(p, kicker, 0.01));
  MotionCommand kick;
  kick.kick = true;
  kick.kick_direction = Vector2d(1.0, 0.0);
  kick.kick_speed = 2.0;
  world.set_command({kHome, 1}, kick);

  world.step();
  const auto kicked = of_kind(world.poll_events(), PhysicsEventKind::BallKicked);
  ASSERT_EQ(kicked.size(), 1U);
  EXPECT_EQ(kicked[0].robot, (RobotId{kHome, 1}));
  const Vector2d start = world.ball_state().position;
  double previous_speed = world.ball_state().velocity.norm();
  EXPECT_GT(previous_speed, 1.9);

  int steps_to_rest = 0;
  for (int i = 0; i < 1000 && world.ball_state().velocity.norm() > 0; ++i) {
    world.step();
    const double speed = world.ball_state().velocity.norm();
    EXPECT_LE(speed, previous_speed) << "step " << i;
    previous_speed = speed;
    ++steps_to_rest;
  }
  EXPECT_EQ(world.ball_state().velocity.norm(), 0.0) << "the ball never came to rest";
  const double travelled = world.ball_state().position.x() - start.x();
  EXPECT_GT(travelled, 1.5);
  EXPECT_LT(travelled, 4.0);
  EXPECT_NEAR(world.ball_state().position.y(), 0.0, 1e-6);
  EXPECT_GT(steps_to_rest, 100);  // it rolled for more than a second, not stopped dead
}

TEST(PhysicsWorldTest, KickNeedsTheBallWithinReachInFront) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const Pose robot{Vector2d(0.0, 1.0), 0.0};
  world.add_robot({kHome, 1}, robot);
  const Vector2d behind = robot.position - Vector2d(p.robot.radius + p.ball.radius + 0.01, 0.0);
  world.place_ball(behind);
  MotionCommand kick;
  kick.kick = true;
  kick.kick_direction = Vector2d(-1.0, 0.0);
  kick.kick_speed = 2.0;
  world.set_command({kHome, 1}, kick);
  const auto events = run(world, 50);
  EXPECT_TRUE(of_kind(events, PhysicsEventKind::BallKicked).empty());
  EXPECT_EQ(world.ball_state().velocity.norm(), 0.0);

  // Straight ahead but out of reach: nothing either, until the robot walks up to it.
  world.place_ball(ball_in_front(p, robot, 0.3));
  kick.kick_direction = Vector2d(1.0, 0.0);
  world.set_command({kHome, 1}, kick);
  EXPECT_TRUE(of_kind(run(world, 20), PhysicsEventKind::BallKicked).empty());
  kick.velocity = Vector2d(0.2, 0.0);
  world.set_command({kHome, 1}, kick);
  const auto walked = run(world, 300);
  EXPECT_EQ(of_kind(walked, PhysicsEventKind::BallKicked).size(), 1U) << "armed kick fires once";
  EXPECT_GT(world.ball_state().velocity.x(), 0.5);
}

TEST(PhysicsWorldTest, KickSpeedIsLimitedByTheRobot) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const Pose kicker{Vector2d(-2.0, 0.0), 0.0};
  world.add_robot({kHome, 1}, kicker);
  world.place_ball(ball_in_front(p, kicker, 0.0));
  MotionCommand kick;
  kick.kick = true;
  kick.kick_direction = Vector2d(3.0, 0.0);
  kick.kick_speed = 50.0;
  world.set_command({kHome, 1}, kick);
  world.step();
  EXPECT_LE(world.ball_state().velocity.norm(), p.robot.kick_speed + 1e-6);
  EXPECT_GT(world.ball_state().velocity.norm(), 0.9 * p.robot.kick_speed);
}

// A kick is a motion: the robot cannot kick again until kick_recovery has passed. Two robots at
// the ball used to kick it back and forth at every step, and it went nowhere.
TEST(PhysicsWorldTest, ARobotKicksAgainOnlyAfterItsKickRecovery) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const Pose kicker{Vector2d(-2.0, 0.0), 0.0};
  world.add_robot({kHome, 1}, kicker);
  MotionCommand kick;
  kick.kick = true;
  kick.kick_direction = Vector2d(1.0, 0.0);
  kick.kick_speed = p.robot.kick_speed;
  const auto kicks_within = [&](int steps) {
    world.place_ball(ball_in_front(p, kicker, 0.0));
    world.set_command({kHome, 1}, kick);
    return of_kind(run(world, steps), PhysicsEventKind::BallKicked).size();
  };
  EXPECT_EQ(kicks_within(1), 1u);
  const int recovery_steps = static_cast<int>(p.robot.kick_recovery / p.step_seconds);
  EXPECT_EQ(kicks_within(recovery_steps / 2), 0u);  // the ball back in front, the kick armed
  EXPECT_EQ(kicks_within(recovery_steps), 1u);      // it fires once the robot has recovered
}

TEST(PhysicsWorldTest, RobotNeverExceedsItsMaxSpeedAccelerationOrTurnRate) {
  for (const Profile& p : {legged_profile(), midsize_profile()}) {
    SCOPED_TRACE(p.name);
    PhysicsWorld world(p);
    world.add_robot({kAway, 2}, Pose{Vector2d(0.0, 0.0), 0.0});
    MotionCommand c;
    c.velocity = Vector2d(30.0, 20.0);
    c.turn_rate = 100.0;
    world.set_command({kAway, 2}, c);
    const double dt = p.step_seconds;
    double previous_speed = 0;
    double top = 0;
    for (int i = 0; i < 400; ++i) {
      if (i == 200) {  // reverse hard: braking is limited too
        c.velocity = -c.velocity;
        world.set_command({kAway, 2}, c);
      }
      Vector2d before = world.robot_state({kAway, 2}).velocity;
      world.step();
      const RobotState s = world.robot_state({kAway, 2});
      const double speed = s.velocity.norm();
      EXPECT_LE(speed, p.robot.max_speed * (1 + 1e-6)) << "step " << i;
      EXPECT_LE((s.velocity - before).norm(), p.robot.max_acceleration * dt * (1 + 1e-5))
          << "step " << i;
      EXPECT_LE(std::abs(s.turn_rate), p.robot.max_turn_rate * (1 + 1e-6));
      top = std::max(top, speed);
      previous_speed = speed;
    }
    EXPECT_GT(top, 0.999 * p.robot.max_speed) << "the robot should reach its top speed";
    EXPECT_GT(previous_speed, 0.0);
  }
}

TEST(PhysicsWorldTest, HeadingCommandTurnsAtMaxRateAndSettlesOnTarget) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.add_robot({kHome, 3}, Pose{Vector2d(0.0, 0.0), 0.0});
  MotionCommand c;
  c.heading = std::numbers::pi / 2;
  world.set_command({kHome, 3}, c);
  world.step();
  EXPECT_NEAR(world.robot_state({kHome, 3}).pose.heading, p.robot.max_turn_rate * p.step_seconds,
              1e-5);
  run(world, 200);
  EXPECT_NEAR(world.robot_state({kHome, 3}).pose.heading, std::numbers::pi / 2, 1e-5);
  EXPECT_NEAR(world.robot_state({kHome, 3}).turn_rate, 0.0, 1e-3);
  EXPECT_EQ(world.robot_state({kHome, 3}).pose.position, Vector2d(0.0, 0.0));
}

TEST(PhysicsWorldTest, BallShotIntoAGoalGivesAGoalEvent) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.place_ball(Vector2d(2.4, 0.1), Vector2d(2.0, 0.0));
  const auto events = run(world, 100);
  const auto goals = of_kind(events, PhysicsEventKind::BallInGoal);
  ASSERT_EQ(goals.size(), 1U);
  EXPECT_EQ(goals[0].goal_team, kAway);  // the goal at positive x is the away team's
  EXPECT_DOUBLE_EQ(goals[0].point.x(), 0.5 * p.field.length);
  EXPECT_NEAR(goals[0].point.y(), 0.1, 1e-6);
  EXPECT_TRUE(of_kind(events, PhysicsEventKind::BallOut).empty());
  // The net holds it: the ball stays behind the line.
  EXPECT_GT(world.ball_state().position.x(), 0.5 * p.field.length);
  EXPECT_LT(world.ball_state().position.x(), 0.5 * p.field.length + p.field.goal_depth);

  world.place_ball(Vector2d(-2.4, -0.2), Vector2d(-2.0, 0.0));
  const auto home_goal = of_kind(run(world, 100), PhysicsEventKind::BallInGoal);
  ASSERT_EQ(home_goal.size(), 1U);
  EXPECT_EQ(home_goal[0].goal_team, kHome);
}

TEST(PhysicsWorldTest, BallOverTheTouchlineGivesAnOutEventAtTheCrossingPoint) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.place_ball(Vector2d(0.5, 1.7), Vector2d(0.5, 1.0));
  const auto events = run(world, 150);
  const auto outs = of_kind(events, PhysicsEventKind::BallOut);
  ASSERT_EQ(outs.size(), 1U) << "one crossing, reported once";
  EXPECT_EQ(outs[0].line, BoundaryLine::Touchline);
  EXPECT_DOUBLE_EQ(outs[0].point.y(), 0.5 * p.field.width);
  // Travelling at 1:2, it passed y = 2 + r about (0.3 + r) / 2 further along in x.
  EXPECT_NEAR(outs[0].point.x(), 0.5 + (0.3 + p.ball.radius) / 2.0, 0.02);
  // The outer wall stopped it beyond the line.
  EXPECT_LT(world.ball_state().position.y(), 0.5 * p.field.width + p.field.margin);
}

TEST(PhysicsWorldTest, BallOverTheGoalLineBesideTheGoalIsOutNotAGoal) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.place_ball(Vector2d(-2.7, 1.2), Vector2d(-1.0, 0.0));
  const auto events = run(world, 100);
  EXPECT_TRUE(of_kind(events, PhysicsEventKind::BallInGoal).empty());
  const auto outs = of_kind(events, PhysicsEventKind::BallOut);
  ASSERT_EQ(outs.size(), 1U);
  EXPECT_EQ(outs[0].line, BoundaryLine::GoalLine);
  EXPECT_EQ(outs[0].goal_team, kHome);
  EXPECT_NEAR(outs[0].point.y(), 1.2, 1e-6);
}

TEST(PhysicsWorldTest, BallPlacedBackCanGoOutAgain) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.place_ball(Vector2d(0.0, 1.8), Vector2d(0.0, 1.0));
  EXPECT_EQ(of_kind(run(world, 100), PhysicsEventKind::BallOut).size(), 1U);
  world.place_ball(Vector2d(1.0, -1.8), Vector2d(0.0, -1.0));
  const auto again = of_kind(run(world, 100), PhysicsEventKind::BallOut);
  ASSERT_EQ(again.size(), 1U);
  EXPECT_DOUBLE_EQ(again[0].point.y(), -0.5 * p.field.width);
}

TEST(PhysicsWorldTest, BallHittingAPostGivesAPostEventAndBouncesBack) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const double post_y = 0.5 * p.field.goal_width + p.field.post_radius;
  world.place_ball(Vector2d(2.0, post_y), Vector2d(2.0, 0.0));
  const auto events = run(world, 100);
  const auto posts = of_kind(events, PhysicsEventKind::BallHitPost);
  ASSERT_EQ(posts.size(), 1U);
  EXPECT_EQ(posts[0].goal_team, kAway);
  EXPECT_NEAR(posts[0].point.x(), 0.5 * p.field.length, 1e-6);
  EXPECT_NEAR(posts[0].point.y(), post_y, 1e-6);
  EXPECT_TRUE(of_kind(events, PhysicsEventKind::BallInGoal).empty());
  EXPECT_LT(world.ball_state().position.x(), 0.5 * p.field.length);
}

TEST(PhysicsWorldTest, RobotRunningIntoTheBallTouchesAndPushesIt) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.add_robot({kAway, 4}, Pose{Vector2d(1.0, 0.0), std::numbers::pi});
  world.place_ball(Vector2d(0.5, 0.0));
  MotionCommand c;
  c.velocity = Vector2d(-0.35, 0.0);
  world.set_command({kAway, 4}, c);
  const auto touches = of_kind(run(world, 200), PhysicsEventKind::BallTouched);
  ASSERT_FALSE(touches.empty());
  EXPECT_EQ(touches[0].robot, (RobotId{kAway, 4}));
  EXPECT_LT(world.ball_state().position.x(), 0.4);
}

TEST(PhysicsWorldTest, DribbleKeepsTheBallJustInFrontAtDribbleSpeed) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  const Pose start{Vector2d(-2.0, -1.0), 0.0};
  world.add_robot({kHome, 2}, start);
  world.place_ball(ball_in_front(p, start, 0.02));
  MotionCommand c;
  c.dribble = true;
  c.velocity = Vector2d(0.35, 0.0);
  c.turn_rate = 0.3;  // a gentle curve: the ball must follow the turning front
  world.set_command({kHome, 2}, c);
  const auto events = run(world, 300);
  const RobotState s = world.robot_state({kHome, 2});
  EXPECT_TRUE(s.dribbling);
  EXPECT_LE(s.velocity.norm(), p.robot.dribble_speed * (1 + 1e-6));
  EXPECT_GT((s.pose.position - start.position).norm(), 0.5) << "it moved with the ball";
  const Vector2d to_ball = world.ball_state().position - s.pose.position;
  const Vector2d facing(std::cos(s.pose.heading), std::sin(s.pose.heading));
  EXPECT_LT(to_ball.norm() - p.robot.radius - p.ball.radius, p.robot.dribble_distance);
  EXPECT_GT(to_ball.normalized().dot(facing), std::cos(p.robot.kick_half_angle));
  EXPECT_FALSE(of_kind(events, PhysicsEventKind::BallTouched).empty())
      << "taking control counts as touching";

  // Dropping the flag lets the ball go: the robot walks on, the ball is left behind.
  c.dribble = false;
  c.turn_rate = 0;
  c.velocity = Vector2d(0.0, 0.35);
  world.set_command({kHome, 2}, c);
  run(world, 100);
  EXPECT_FALSE(world.robot_state({kHome, 2}).dribbling);
}

// A dribbler takes hold of a ball that comes at it slowly, not of one kicked past it: every kick
// out of a duel used to be caught by the opponent's dribbler at once, and the two robots pushed
// the ball between them for minutes.
TEST(PhysicsWorldTest, ADribblerTrapsASlowBallButNotAFastOne) {
  const Profile p = legged_profile();
  for (const double speed : {0.5 * p.robot.trap_speed(), 2.0 * p.robot.trap_speed()}) {
    PhysicsWorld world(p);
    const Pose robot{Vector2d(0.0, 0.0), 0.0};
    world.add_robot({kHome, 2}, robot);
    // The ball rolls across the robot's front, through the band where the dribbler reaches it.
    const double lane = p.robot.radius + p.ball.radius + 0.5 * p.robot.dribble_distance;
    world.place_ball(Vector2d(lane, -0.12), Vector2d(0.0, speed));
    MotionCommand c;
    c.dribble = true;
    world.set_command({kHome, 2}, c);
    run(world, 200);
    EXPECT_EQ(world.robot_state({kHome, 2}).dribbling, speed < p.robot.trap_speed())
        << "ball at " << speed << " m/s";
  }
}

TEST(PhysicsWorldTest, InactiveRobotLeavesTheFieldAndTheBallPassesThrough) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.add_robot({kHome, 1}, Pose{Vector2d(1.0, 0.0), 0.0});
  world.set_robot_active({kHome, 1}, false);
  EXPECT_FALSE(world.robot_state({kHome, 1}).active);
  MotionCommand c;
  c.velocity = Vector2d(0.3, 0.0);
  world.set_command({kHome, 1}, c);  // ignored: it is off the field
  world.place_ball(Vector2d(0.0, 0.0), Vector2d(2.0, 0.0));
  const auto events = run(world, 100);
  EXPECT_TRUE(of_kind(events, PhysicsEventKind::BallTouched).empty());
  EXPECT_GT(world.ball_state().position.x(), 1.5);
  EXPECT_EQ(world.robot_state({kHome, 1}).pose.position, Vector2d(1.0, 0.0));

  world.set_robot_active({kHome, 1}, true);
  world.place_robot({kHome, 1}, Pose{Vector2d(0.0, -1.0), 1.0});
  world.set_command({kHome, 1}, c);
  run(world, 50);
  EXPECT_TRUE(world.robot_state({kHome, 1}).active);
  EXPECT_GT(world.robot_state({kHome, 1}).pose.position.x(), 0.05);
}

TEST(PhysicsWorldTest, WallsKeepABallInsideTheArena) {
  const Profile p = midsize_profile();
  PhysicsWorld world(p);
  world.place_ball(Vector2d(0.0, 0.0), Vector2d(4.0, 7.0));
  run(world, 1000);
  const Vector2d b = world.ball_state().position;
  EXPECT_LT(std::abs(b.x()), 0.5 * p.field.length + p.field.margin);
  EXPECT_LT(std::abs(b.y()), 0.5 * p.field.width + p.field.margin);
}

TEST(PhysicsWorldTest, RobotsCollideInsteadOfPassingThroughEachOther) {
  const Profile p = legged_profile();
  PhysicsWorld world(p);
  world.add_robot({kHome, 1}, Pose{Vector2d(-0.5, 0.0), 0.0});
  world.add_robot({kAway, 1}, Pose{Vector2d(0.5, 0.0), std::numbers::pi});
  MotionCommand towards;
  towards.velocity = Vector2d(0.35, 0.0);
  world.set_command({kHome, 1}, towards);
  towards.velocity = Vector2d(-0.35, 0.0);
  world.set_command({kAway, 1}, towards);
  run(world, 400);
  const double gap = world.robot_state({kAway, 1}).pose.position.x() -
                     world.robot_state({kHome, 1}).pose.position.x();
  EXPECT_GT(gap, 2 * p.robot.radius - 0.02);
}

TEST(PhysicsWorldTest, SnapshotListsEveryRobotInTeamAndNumberOrder) {
  PhysicsWorld world(legged_profile());
  world.add_robot({kAway, 3}, Pose{Vector2d(1.0, 0.0), 0.0});
  world.add_robot({kHome, 2}, Pose{Vector2d(-1.0, 0.5), 0.0});
  world.add_robot({kAway, 1}, Pose{Vector2d(2.0, 0.0), 0.0});
  world.place_ball(Vector2d(0.3, 0.2));
  run(world, 10);
  const WorldSnapshot s = world.snapshot();
  ASSERT_EQ(s.robots.size(), 3U);
  EXPECT_EQ(s.robots[0].id, (RobotId{kHome, 2}));
  EXPECT_EQ(s.robots[1].id, (RobotId{kAway, 1}));
  EXPECT_EQ(s.robots[2].id, (RobotId{kAway, 3}));
  EXPECT_EQ(s.robots[0].pose.position, world.robot_state({kHome, 2}).pose.position);
  EXPECT_EQ(s.ball.position, world.ball_state().position);
  EXPECT_DOUBLE_EQ(s.time, 0.1);
  EXPECT_EQ(world.steps(), 10);
}

TEST(PhysicsWorldTest, PollingReturnsEachEventOnce) {
  PhysicsWorld world(legged_profile());
  world.place_ball(Vector2d(2.4, 0.0), Vector2d(2.0, 0.0));
  for (int i = 0; i < 100; ++i) world.step();
  EXPECT_EQ(of_kind(world.poll_events(), PhysicsEventKind::BallInGoal).size(), 1U);
  EXPECT_TRUE(world.poll_events().empty());
}

TEST(PhysicsWorldTest, RejectsRobotsTheProfileDoesNotHave) {
  PhysicsWorld world(legged_profile());
  world.add_robot({kHome, 4}, Pose{});
  EXPECT_THROW(world.add_robot({kHome, 4}, Pose{}), std::invalid_argument);
  EXPECT_THROW(world.add_robot({kHome, 5}, Pose{}), std::invalid_argument);
  EXPECT_THROW(world.add_robot({2, 1}, Pose{}), std::invalid_argument);
  EXPECT_THROW(world.robot_state({kAway, 1}), std::out_of_range);
  EXPECT_TRUE(world.has_robot({kHome, 4}));
  EXPECT_FALSE(world.has_robot({kAway, 4}));
  EXPECT_FALSE(world.has_robot({kAway, 9}));
}

TEST(PhysicsWorldTest, NonFiniteCommandsAreIgnoredNotPropagated) {
  PhysicsWorld world(legged_profile());
  world.add_robot({kHome, 1}, Pose{});
  MotionCommand c;
  c.velocity = Vector2d(std::nan(""), 0.2);
  c.turn_rate = std::numeric_limits<double>::infinity();
  world.set_command({kHome, 1}, c);
  run(world, 50);
  const RobotState s = world.robot_state({kHome, 1});
  EXPECT_TRUE(s.pose.position.allFinite());
  EXPECT_TRUE(std::isfinite(s.pose.heading));
  EXPECT_EQ(s.pose.position.x(), 0.0);
  EXPECT_GT(s.pose.position.y(), 0.0);
}

// The architecture's invariant: only sim/physics/ includes Box2D, and its public headers do not,
// so no other target can come to depend on it.
TEST(PhysicsWorldTest, OnlyPhysicsSourcesIncludeBox2D) {
  namespace fs = std::filesystem;
  const fs::path root = HUDDLE_SOURCE_DIR;
  std::vector<std::string> offenders;
  for (const char* dir : {"compiler", "sim", "server", "cli", "bench"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const fs::path& path = entry.path();
      if (!entry.is_regular_file()) continue;
      const std::string ext = path.extension().string();
      if (ext != ".h" && ext != ".cpp" && ext != ".hpp" && ext != ".cc") continue;
      const std::string rel = fs::relative(path, root).generic_string();
      const bool physics_source = rel.starts_with("sim/physics/") &&
                                  (ext == ".cpp" || rel.starts_with("sim/physics/internal/"));
      if (physics_source) continue;
      std::ifstream in(path);
      std::stringstream text;
      text << in.rdbuf();
      const std::string& t = text.str();
      if (t.find("<box2d/") != std::string::npos || t.find("\"box2d/") != std::string::npos) {
        offenders.push_back(rel);
      }
    }
  }
  EXPECT_TRUE(offenders.empty()) << "includes Box2D: " << ::testing::PrintToString(offenders);
}

}  // namespace
}  // namespace huddle::sim::physics
