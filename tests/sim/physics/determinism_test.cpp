// Same inputs, same trajectory, bit for bit (like Box2D's test_determinism): two worlds stepped
// with the same scripted commands agree exactly, and a 2000-step scripted match on each profile
// follows the trace recorded in testdata/scripted_<profile>.trace: every 100 steps the bodies'
// positions (to the millimetre), the kicks and touches so far, and a digest of every double of
// the 100 steps' states.
//
// The traces change whenever the physics does (a profile figure, a body's material, the
// controller, Box2D's version). After an intended change, review their diff and re-record them
// with the change (the switch is the physics' own, tests/golden_file.h):
//   UPDATE_PHYSICS_GOLDEN=1 <build>/tests/sim/physics/sim_physics_test
//       --gtest_filter='DeterminismTest.*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/physics/physics_world.h"
#include "tests/golden_file.h"

namespace huddle::sim::physics {
namespace {

using Eigen::Vector2d;

constexpr int kGoldenSteps = 2000;
constexpr int kStepsPerTraceLine = 100;

// Both teams at full strength in a kickoff-like layout.
void add_teams(PhysicsWorld& world) {
  const Profile& p = world.profile();
  for (int team : {kHome, kAway}) {
    for (int n = 1; n <= p.team_size; ++n) {
      const double x = -attack_direction(team) * (0.15 + 0.2 * n) * 0.5 * p.field.length;
      const double y = (n % 2 == 0 ? 1.0 : -1.0) * 0.15 * n * 0.5 * p.field.width;
      world.add_robot({team, n}, Pose{Vector2d(x, y), team == kHome ? 0.0 : 3.14159});
    }
  }
}

struct Counts {
  int kicks = 0;
  int touches = 0;
  int restarts = 0;
};

// One step of a closed-loop scripted game: every robot runs at the ball facing it, dribbles in
// alternating spells, and kicks it towards the goal it attacks; a ball that leaves the field is
// put back near the centre. Closed loop, so a difference in one bit grows instead of fading.
void scripted_step(PhysicsWorld& world, int step, Counts& counts) {
  const Profile& p = world.profile();
  const BallState ball = world.ball_state();
  for (RobotId id : world.robots()) {
    const RobotState s = world.robot_state(id);
    const Vector2d to_ball = ball.position - s.pose.position;
    MotionCommand c;
    c.velocity = to_ball.normalized() * 10.0;
    c.heading = std::atan2(to_ball.y(), to_ball.x());
    c.dribble = (step / 150 + id.number) % 3 == 0;
    c.kick = !c.dribble;
    c.kick_direction =
        Vector2d(attack_direction(id.team) * 0.5 * p.field.length, 0.0) - ball.position;
    c.kick_speed = 10.0;
    world.set_command(id, c);
  }
  world.step();
  bool out = false;
  for (const PhysicsEvent& e : world.poll_events()) {
    counts.kicks += e.kind == PhysicsEventKind::BallKicked;
    counts.touches += e.kind == PhysicsEventKind::BallTouched;
    out = out || e.kind == PhysicsEventKind::BallInGoal || e.kind == PhysicsEventKind::BallOut;
  }
  if (out) {
    ++counts.restarts;
    world.place_ball(Vector2d(0.0, 0.1 * (counts.restarts % 5 - 2)));
  }
}

// Every double of the world's state, in a fixed order.
std::vector<double> state_words(const PhysicsWorld& world) {
  const WorldSnapshot s = world.snapshot();
  std::vector<double> w = {s.time, s.ball.position.x(), s.ball.position.y(), s.ball.velocity.x(),
                           s.ball.velocity.y()};
  for (const RobotState& r : s.robots) {
    w.insert(w.end(), {r.pose.position.x(), r.pose.position.y(), r.pose.heading, r.velocity.x(),
                       r.velocity.y(), r.turn_rate, r.dribbling ? 1.0 : 0.0});
  }
  return w;
}

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

TEST(DeterminismTest, SameScriptedCommandsGiveBitIdenticalStates) {
  for (const Profile& p : {legged_profile(), midsize_profile()}) {
    SCOPED_TRACE(p.name);
    PhysicsWorld a(p);
    PhysicsWorld b(p);
    add_teams(a);
    add_teams(b);
    Counts ca;
    Counts cb;
    for (int step = 0; step < 1000; ++step) {
      scripted_step(a, step, ca);
      scripted_step(b, step, cb);
      const std::vector<double> wa = state_words(a);
      const std::vector<double> wb = state_words(b);
      ASSERT_EQ(wa.size(), wb.size());
      ASSERT_EQ(std::memcmp(wa.data(), wb.data(), wa.size() * sizeof(double)), 0)
          << "diverged at step " << step;
    }
    EXPECT_GT(ca.kicks + ca.touches, 0) << "the script must make robots meet the ball";
    EXPECT_EQ(ca.kicks, cb.kicks);
  }
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", metres);
  return std::string(text) == "-0.000" ? "0.000" : text;
}

TEST(DeterminismTest, ScriptedMatchFollowsTheGoldenTrace) {
  for (const Profile& p : {legged_profile(), midsize_profile()}) {
    SCOPED_TRACE(p.name);
    PhysicsWorld world(p);
    add_teams(world);
    Counts counts;
    std::string trace = "# " + std::to_string(kGoldenSteps) + " scripted steps on the " + p.name +
                        " profile (tests/sim/physics/determinism_test.cpp)\n";
    std::uint64_t hash = 1469598103934665603ULL;
    for (int step = 1; step <= kGoldenSteps; ++step) {
      scripted_step(world, step - 1, counts);
      const std::vector<double> w = state_words(world);
      hash = fnv1a(hash, w.data(), w.size() * sizeof(double));
      if (step % kStepsPerTraceLine != 0) continue;
      const WorldSnapshot s = world.snapshot();
      char digest[17];
      std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(hash));
      trace += "step " + std::to_string(step) + " kicks " + std::to_string(counts.kicks) +
               " touches " + std::to_string(counts.touches) + " digest " + digest + "\n  ball " +
               millimetres(s.ball.position.x()) + "," + millimetres(s.ball.position.y()) + "\n ";
      for (const RobotState& r : s.robots) {
        trace += " " + millimetres(r.pose.position.x()) + "," + millimetres(r.pose.position.y());
      }
      trace += "\n";
      hash = 1469598103934665603ULL;
    }
    // A trajectory in which nothing happens would match under many broken physics.
    EXPECT_GT(counts.kicks, 5);
    EXPECT_GT(counts.touches, 5);
    golden::expect_matches("tests/sim/physics/testdata/scripted_" + p.name + ".trace", trace,
                           "UPDATE_PHYSICS_GOLDEN");
  }
}

}  // namespace
}  // namespace huddle::sim::physics
