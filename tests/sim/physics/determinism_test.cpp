// Same inputs, same trajectory, bit for bit (like Box2D's test_determinism): two worlds stepped
// with the same scripted commands agree exactly, and a 2000-step scripted match hashes to the
// value recorded in testdata/physics_golden_hash.txt.
//
// The golden hash changes whenever the physics does (a profile figure, a body's material, the
// controller, Box2D's version). After an intended change, regenerate it and commit the new file
// with the change:
//   UPDATE_DETERMINISM_HASH=1 <build>/tests/sim/physics/sim_physics_test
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

namespace huddle::sim::physics {
namespace {

using Eigen::Vector2d;

const char* const kGoldenPath =
    HUDDLE_SOURCE_DIR "/tests/sim/physics/testdata/physics_golden_hash.txt";
constexpr int kGoldenSteps = 2000;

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

TEST(DeterminismTest, ScriptedMatchMatchesTheGoldenHash) {
  PhysicsWorld world(legged_profile());
  add_teams(world);
  Counts counts;
  std::uint64_t hash = 1469598103934665603ULL;
  for (int step = 0; step < kGoldenSteps; ++step) {
    scripted_step(world, step, counts);
    const std::vector<double> w = state_words(world);
    hash = fnv1a(hash, w.data(), w.size() * sizeof(double));
  }
  // A trajectory in which nothing happens would hash the same under many broken physics.
  EXPECT_GT(counts.kicks, 5);
  EXPECT_GT(counts.touches, 5);

  std::ostringstream hex;
  hex << "0x" << std::hex << hash;
  if (std::getenv("UPDATE_DETERMINISM_HASH") != nullptr) {
    std::ofstream out(kGoldenPath);
    out << "# FNV-1a-64 of every state double over " << kGoldenSteps
        << " scripted legged steps (tests/sim/physics/determinism_test.cpp).\n"
        << "# Regenerate after an intended physics change: UPDATE_DETERMINISM_HASH=1 "
           "sim_physics_test --gtest_filter='DeterminismTest.*'\n"
        << hex.str() << "\n";
    ASSERT_TRUE(out.good()) << "cannot write " << kGoldenPath;
    return;
  }
  std::ifstream in(kGoldenPath);
  ASSERT_TRUE(in.good()) << "missing " << kGoldenPath
                         << "; run with UPDATE_DETERMINISM_HASH=1 to create it";
  std::string line;
  std::string golden;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') golden = line;
  }
  EXPECT_EQ(hex.str(), golden) << "the physics changed; if on purpose, regenerate (see the top "
                                  "of determinism_test.cpp)";
}

}  // namespace
}  // namespace huddle::sim::physics
