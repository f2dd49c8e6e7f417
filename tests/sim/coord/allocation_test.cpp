#include "sim/coord/allocation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/common/random.h"
#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

constexpr std::int32_t kM1 = 1, kM2 = 2, kM4 = 4;  // Spaan et al.'s role names as indices

std::vector<std::int32_t> run_allocate(const std::vector<std::int32_t>& roles,
                                       const std::vector<std::int32_t>& previous,
                                       const std::vector<double>& utilities) {
  std::vector<std::int32_t> assigned(previous.size(), -7);
  allocate(roles, previous, utilities, assigned);
  return assigned;
}

// Row s, column i: robot i's utility for the role of slot s. Robots: r1 slow and deep, r2
// fastest, r3 furthest up, r4 widest.
std::vector<double> spaan_utilities(const std::vector<std::int32_t>& roles,
                                    const std::vector<int>& robots) {
  // F_m1 = -timeToBall, F_m4 = self.x, F_m2 = self.y, per robot 1..4.
  const double time_to_ball[] = {0, 3.0, 1.0, 2.0, 2.5};
  const double x[] = {0, -1.0, -2.0, 2.0, -1.5};
  const double y[] = {0, 0.5, -0.2, 0.1, 1.5};
  std::vector<double> utilities;
  for (std::int32_t role : roles) {
    for (int robot : robots) {
      utilities.push_back(role == kM1 ? -time_to_ball[robot] : role == kM4 ? x[robot] : y[robot]);
    }
  }
  return utilities;
}

TEST(AllocationTest, SpaanWorkedExampleFillsM1M4M4M2InPriorityOrder) {
  const std::vector<std::int32_t> m_prime{kM1, kM4, kM4, kM2};
  const std::vector<int> robots{1, 2, 3, 4};
  // m1 to the fastest (r2); m4 to the furthest up of the rest (r3), then the next (r1); m2 to
  // the one left (r4).
  EXPECT_EQ(run_allocate(m_prime, {-1, -1, -1, -1}, spaan_utilities(m_prime, robots)),
            (std::vector<std::int32_t>{kM4, kM1, kM4, kM2}));
}

TEST(AllocationTest, SpaanWorkedExampleWithThreeAgentsLeavesM2Unfilled) {
  // |N| = 3: M' is still {m1, m4, m4, m2}; the least important role goes unassigned. Robot 1 is
  // out, so r4, the best at m2, takes the second m4 instead.
  const std::vector<std::int32_t> m_prime{kM1, kM4, kM4, kM2};
  const std::vector<int> robots{2, 3, 4};
  EXPECT_EQ(run_allocate(m_prime, {-1, -1, -1}, spaan_utilities(m_prime, robots)),
            (std::vector<std::int32_t>{kM1, kM4, kM4}));
}

TEST(AllocationTest, KeepsHoldersAsFarAsTheRoleRepeatsBestHoldersFirst) {
  // Three robots held role 7, the new play has it twice: the two with the best utility for it
  // keep it; the third (and robot 3, whose role 9 is gone) share the rest.
  const std::vector<std::int32_t> roles{5, 7, 7, 6};
  const std::vector<std::int32_t> previous{7, 7, 9, 7};
  std::vector<double> utilities(16, 0.0);
  utilities[1 * 4 + 0] = 1;  // slot 1 (role 7): robot 0
  utilities[1 * 4 + 1] = 3;  //                  robot 1
  utilities[1 * 4 + 3] = 2;  //                  robot 3
  utilities[2 * 4 + 0] = 1;
  utilities[2 * 4 + 1] = 3;
  utilities[2 * 4 + 3] = 2;
  utilities[0 * 4 + 2] = 5;  // slot 0 (role 5): robot 2 is best
  EXPECT_EQ(run_allocate(roles, previous, utilities), (std::vector<std::int32_t>{6, 7, 5, 7}));
}

TEST(AllocationTest, TiesGoToTheLowerNumberAndUnknownUtilitiesRankLast) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double unknown = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(run_allocate({3, 4}, {-1, -1}, {1, 1, 1, 1}), (std::vector<std::int32_t>{3, 4}));
  EXPECT_EQ(run_allocate({3, 4, 5}, {-1, -1, -1}, {nan, unknown, 0, 0, 0, 0, 0, 0, 0}),
            (std::vector<std::int32_t>{4, 5, 3}));
  // A robot nobody has heard from still gets a role when it is the only one left.
  EXPECT_EQ(run_allocate({3, 4}, {-1, -1}, {0, unknown, 0, unknown}),
            (std::vector<std::int32_t>{3, 4}));
}

TEST(AllocationTest, MoreRolesThanRobotsLeavesTheLastUnfilledFewerLeavesRobotsIdle) {
  EXPECT_EQ(run_allocate({3}, {-1, -1}, {0, 1}), (std::vector<std::int32_t>{-1, 3}));
  EXPECT_EQ(run_allocate({3, 4, 5}, {-1}, {0, 0, 0}), (std::vector<std::int32_t>{3}));
}

TEST(AllocationTest, PreservationPropertyOverRandomAssignments) {
  Random random = Random::stream(20240611, "allocation-property");
  for (int trial = 0; trial < 2000; ++trial) {
    const auto n = static_cast<std::size_t>(1 + random.below(kMaxRobots));
    std::vector<std::int32_t> roles(n), previous(n);
    for (auto& role : roles) role = static_cast<std::int32_t>(random.below(4));
    for (auto& role : previous) role = static_cast<std::int32_t>(random.below(6)) - 1;
    std::vector<double> utilities(n * n);
    for (auto& utility : utilities) utility = std::floor(random.uniform(-3, 3));
    const std::vector<std::int32_t> assigned = run_allocate(roles, previous, utilities);

    std::vector<std::int32_t> sorted_roles = roles, sorted_assigned = assigned;
    std::sort(sorted_roles.begin(), sorted_roles.end());
    std::sort(sorted_assigned.begin(), sorted_assigned.end());
    ASSERT_EQ(sorted_assigned, sorted_roles) << "trial " << trial;
    for (std::int32_t role = 0; role < 4; ++role) {
      const auto wanted = std::count(roles.begin(), roles.end(), role);
      const auto held = std::count(previous.begin(), previous.end(), role);
      std::ptrdiff_t kept = 0;
      for (std::size_t i = 0; i < n; ++i) kept += previous[i] == role && assigned[i] == role;
      ASSERT_EQ(kept, std::min(wanted, held)) << "trial " << trial << ", role " << role;
    }
  }
}

TEST(AllocationTest, RuleRoleRanksTheActiveAssignableRobotsByNumber) {
  ir::Play play;
  play.roles_for_count = {{10}, {10, 11}, {10, 11, 12}, {10, 11, 12, 13}};
  const std::vector<int> all{1, 2, 3, 4};
  const std::vector<int> without_two{4, 1, 3};  // the game controller's order does not matter
  const RobotSet four = RobotSet::of(all, 4);
  const RobotSet three = RobotSet::of(without_two, 4);
  EXPECT_EQ(rule_role(play, four, 1), 10);
  EXPECT_EQ(rule_role(play, four, 4), 13);
  EXPECT_EQ(rule_role(play, three, 1), 10);
  EXPECT_EQ(rule_role(play, three, 2), -1);
  EXPECT_EQ(rule_role(play, three, 3), 11);
  EXPECT_EQ(rule_role(play, three, 4), 12);
  EXPECT_EQ(rule_role(play, RobotSet(), 1), -1);
}

}  // namespace
}  // namespace huddle::sim::coord
