#include "sim/physics/raw_box2d_bench.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/physics/physics_world.h"

namespace huddle::sim::physics {
namespace {

// Not a timing assertion (benchmarks live in bench/): both loops must run the bodies they were
// asked for and report a rate.
TEST(RawBox2dBenchTest, BothLoopsStepAndReportARate) {
  const Profile p = legged_profile();
  EXPECT_GT(raw_box2d_steps_per_second(p, p.team_size, 50), 0.0);
  EXPECT_GT(physics_world_steps_per_second(p, p.team_size, 50), 0.0);
}

TEST(RawBox2dBenchTest, DriveStaysWithinTheRobotsLimits) {
  const Profile p = midsize_profile();
  for (int i = 0; i < 8; ++i) {
    const BenchDrive d = bench_drive(p, i, 0.37 * i);
    EXPECT_NEAR(std::hypot(d.vx, d.vy), p.robot.max_speed, 1e-9);
    EXPECT_LE(d.turn_rate, p.robot.max_turn_rate);
  }
}

// A world put through everything a match does to its bodies: robots driven into each other and
// at the ball, a kick, dribbling, spinning past the angle fold, the ball and robots teleported, a
// robot taken off and put back. Returns the recording.
PhysicsRecording record_busy_world() {
  const Profile p = legged_profile();
  PhysicsRecording recording;
  PhysicsRecorder recorder(recording, p);
  PhysicsWorld world(p, &recorder);
  for (int team = 0; team < 2; ++team) {
    for (int number = 1; number <= p.team_size; ++number) {
      const double x = (team == kHome ? -1.0 : 1.0) * (0.3 + 0.25 * number);
      world.add_robot({team, number}, Pose{Eigen::Vector2d(x, 0.1 * number), 0.0});
    }
  }
  world.place_ball(Eigen::Vector2d(0.0, 0.2), Eigen::Vector2d(0.3, 0.0));
  for (int step = 0; step < 3000; ++step) {
    for (RobotId id : world.robots()) {
      const RobotState s = world.robot_state(id);
      const Eigen::Vector2d to_ball = world.ball_state().position - s.pose.position;
      MotionCommand c;
      c.velocity = to_ball.normalized() * p.robot.max_speed;  // everyone at the ball: a scrum
      if (id.number == 1)
        c.turn_rate = p.robot.max_turn_rate;  // spins past the fold
      else
        c.heading = std::atan2(to_ball.y(), to_ball.x());
      c.dribble = id.team == kHome && id.number == 2;
      c.kick = id.team == kAway && id.number == 3 && step % 400 == 0;
      c.kick_direction = to_ball;
      c.kick_speed = 2.0;
      world.set_command(id, c);
    }
    if (step == 700) world.place_ball(Eigen::Vector2d(1.0, -0.5));
    if (step == 900) world.place_robot({kAway, 2}, Pose{Eigen::Vector2d(-1.0, 1.0), 1.0});
    if (step == 1000) world.set_robot_active({kHome, 3}, false);
    if (step == 1200) {
      world.set_robot_active({kHome, 3}, true);
      world.place_robot({kHome, 3}, Pose{Eigen::Vector2d(0.0, -1.0), std::numbers::pi});
    }
    world.step();
    world.poll_events();
  }
  return recording;
}

TEST(RawBox2dBenchTest, ReplayReproducesTheRecordedWorldStepByStep) {
  const PhysicsRecording recording = record_busy_world();
  EXPECT_EQ(recording.steps, 3000);
  EXPECT_EQ(recording.checks.size(), 3000U);
  using K = PhysicsRecording::OpKind;
  for (K kind : {K::AddRobot, K::Velocity, K::Transform, K::Enable, K::Disable, K::Steps}) {
    EXPECT_TRUE(std::any_of(recording.ops.begin(), recording.ops.end(),
                            [kind](const PhysicsRecording::Op& op) { return op.kind == kind; }))
        << "no op of kind " << static_cast<int>(kind);
  }
  const ReplayComparison c = compare_replay(recording);
  EXPECT_EQ(c.steps, 3000);
  EXPECT_EQ(c.mismatched_steps, 0);
  EXPECT_EQ(c.first_mismatch, -1);
  EXPECT_EQ(c.replayed_contacts, c.recorded_contacts);
  // The scrum is real: robots pushing each other and the ball most of the time.
  EXPECT_GT(c.recorded_contacts, 3000U);
  EXPECT_GT(replayed_box2d_steps_per_second(recording), 0.0);
}

// The check can fail: a replay that misses one velocity the world set diverges from then on.
TEST(RawBox2dBenchTest, ReplayMissingAnOpIsCaught) {
  PhysicsRecording recording = record_busy_world();
  std::int64_t steps_before = 0;
  auto it = recording.ops.begin();
  for (; it != recording.ops.end(); ++it) {
    if (it->kind == PhysicsRecording::OpKind::Steps) steps_before += it->steps;
    if (it->kind == PhysicsRecording::OpKind::Velocity && steps_before >= 1500) break;
  }
  ASSERT_NE(it, recording.ops.end());
  recording.ops.erase(it);
  const ReplayComparison c = compare_replay(recording);
  EXPECT_EQ(c.first_mismatch, steps_before);
  EXPECT_GT(c.mismatched_steps, 0);
}

// Recording only reads: the recorded world steps exactly as an unrecorded one.
TEST(RawBox2dBenchTest, RecordingChangesNothing) {
  const Profile p = legged_profile();
  PhysicsRecording recording;
  PhysicsRecorder recorder(recording, p);
  PhysicsWorld recorded(p, &recorder);
  PhysicsWorld plain(p);
  for (PhysicsWorld* w : {&recorded, &plain}) {
    w->add_robot({kHome, 1}, Pose{Eigen::Vector2d(-0.5, 0.0), 0.0});
    w->add_robot({kAway, 1}, Pose{Eigen::Vector2d(0.5, 0.02), 3.0});
    w->place_ball(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.4));
  }
  MotionCommand c;
  c.velocity = Eigen::Vector2d(0.4, 0.0);
  for (int i = 0; i < 300; ++i) {
    recorded.set_command({kHome, 1}, c);
    plain.set_command({kHome, 1}, c);
    recorded.step();
    plain.step();
  }
  const WorldSnapshot a = recorded.snapshot();
  const WorldSnapshot b = plain.snapshot();
  EXPECT_EQ(a.ball.position, b.ball.position);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].pose.position, b.robots[i].pose.position);
    EXPECT_EQ(a.robots[i].velocity, b.robots[i].velocity);
  }
}

}  // namespace
}  // namespace huddle::sim::physics
