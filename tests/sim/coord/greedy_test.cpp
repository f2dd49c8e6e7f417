#include "sim/coord/greedy.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

using testing::greedy_baseline;
using testing::PlaybookBuilder;
using testing::TeamHarness;
using Roles = std::vector<std::int32_t>;

constexpr std::int32_t kGoalkeeper = 0, kAttacker = 1, kDefender = 2, kSupporter = 3;

TEST(GreedyTest, FastestAttacksNearestOurGoalDefendsTheRestSupport) {
  TeamHarness team(greedy_baseline(0));
  team.features(4).time_to_ball = 0.5;  // robot 4 is fastest; robot 2 (x = -0.5) nearest our goal
  team.run(0.05);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kSupporter, kAttacker}));
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).play, 0);
    EXPECT_EQ(team.out(r).leader, -1);
  }
  // Recomputed every tick: robot 3 overtakes robot 4 and becomes the attacker at once.
  team.features(3).time_to_ball = 0.1;
  team.run(0.05);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kAttacker, kSupporter}));
}

TEST(GreedyTest, OneFieldPlayerAttacksTwoAreAttackerAndDefender) {
  TeamHarness team(greedy_baseline(0));
  team.set_active({1, 3});
  team.run(0.05);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kAttacker, -1}));
  team.set_active({1, 3, 4});
  team.run(0.05);
  // Robot 3 is faster (3 s against 4 s); robot 4 is the only one left to defend.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kAttacker, kDefender}));
}

// Robots 2 and 3 both 2 s from the ball, their estimates wobbling by 0.1 s in opposite phase
// (two ticks each way, so that the tick a report takes to arrive does not hide the crossing), as
// two equally suited robots do: the role oscillation McMillen & Veloso describe.
int attacker_switches(TeamHarness& team) {
  int switches = 0;
  for (int tick = 0; tick < 100; ++tick) {
    const bool first_phase = tick % 4 < 2;
    team.features(2).time_to_ball = first_phase ? 2.0 : 2.1;
    team.features(3).time_to_ball = first_phase ? 2.1 : 2.0;
    team.tick();
    switches += team.out(2).has(EventKind::RoleChanged);
  }
  return switches;
}

TEST(GreedyTest, OscillatingTimesToBallFlipTheAttackerWithoutHysteresis) {
  TeamHarness team(greedy_baseline(0));
  team.features(4).time_to_ball = 9;
  team.run(0.05);
  EXPECT_GE(attacker_switches(team), 40);
}

TEST(GreedyTest, HysteresisKeepsTheAttackerUnlessAnotherIsFasterByMore) {
  TeamHarness team(greedy_baseline(0.5));
  team.features(4).time_to_ball = 9;
  team.run(0.05);
  EXPECT_EQ(attacker_switches(team), 0);
  // A robot faster by more than the band does take the role.
  const std::int32_t holder_role = team.out(2).role;
  const int challenger = holder_role == kAttacker ? 3 : 2;
  team.features(challenger).time_to_ball = 1.0;
  team.run(0.05);
  EXPECT_EQ(team.out(challenger).role, kAttacker);
}

TEST(GreedyTest, HysteresisOptionOverridesThePlaybooks) {
  CoordinatorOptions options;
  options.greedy_hysteresis = 0;
  TeamHarness team(greedy_baseline(0.5), options);
  team.features(4).time_to_ball = 9;
  team.run(0.05);
  EXPECT_GE(attacker_switches(team), 40);
}

TEST(GreedyTest, PlaybookWithoutTheGreedyRolesIsRefused) {
  PlaybookBuilder b(2, ir::Scheme::Greedy);
  b.role("Attacker", testing::minus(ir::Feature::TimeToBall))
      .play_order("Only", 1, {}, {"Attacker", "Attacker"})
      .default_play("Only");
  EXPECT_THROW(Coordinator::make(b.build(), 1), std::invalid_argument);
}

}  // namespace
}  // namespace huddle::sim::coord
