#include "sim/physics/raw_box2d_bench.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace huddle::sim::physics
