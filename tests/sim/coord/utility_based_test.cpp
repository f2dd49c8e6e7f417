#include "sim/coord/utility_based.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

using testing::clockwork_orange;
using testing::PlaybookBuilder;
using testing::TeamHarness;
using Roles = std::vector<std::int32_t>;

// Spaan et al. §3.1's example: M' = {m1, m4, m4, m2}, four agents, no FIXED robot. F_m1 is
// -timeToBall, F_m4 self.x, F_m2 self.y (m3 exists but no play uses it).
constexpr std::int32_t kM1 = 0, kM2 = 1, kM4 = 3;

ir::Playbook spaan_example() {
  PlaybookBuilder b(4, ir::Scheme::UtilityBased);
  b.role("m1", testing::minus(ir::Feature::TimeToBall))
      .role("m2", testing::utility_of(ir::Feature::SelfY))
      .role("m3", testing::utility_of(ir::Feature::SelfNumber))
      .role("m4", testing::utility_of(ir::Feature::SelfX))
      .play_order("Example", 1, {}, {"m1", "m4", "m4", "m2"})
      .default_play("Example");
  return b.build();
}

// r1 slow and deep, r2 fastest, r3 furthest up, r4 widest.
void place_spaan_agents(TeamHarness& team) {
  const double time_to_ball[] = {0, 3.0, 1.0, 2.0, 2.5};
  const ir::Point position[] = {{}, {-1.0, 0.5}, {-2.0, -0.2}, {2.0, 0.1}, {-1.5, 1.5}};
  for (int r = 1; r <= 4; ++r) {
    team.features(r).time_to_ball = time_to_ball[r];
    team.features(r).position = position[r];
  }
}

TEST(UtilityBasedTest, SpaanWorkedExampleEveryAgentComputesTheSameAssignment) {
  TeamHarness team(spaan_example());
  place_spaan_agents(team);
  team.run(0.05);
  // m1 to the fastest (r2), m4 to the furthest up (r3), m4 to the next (r1), m2 to r4. Each
  // robot computed this alone, from its own live utilities and the others' reports; that their
  // four answers fit together into M' is the agreement the paper's scheme relies on.
  EXPECT_EQ(team.roles(), (Roles{kM4, kM1, kM4, kM2}));
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).leader, -1);
    EXPECT_FALSE(team.out(r).broadcast.has_value());
    EXPECT_FALSE(team.out(r).fallback);
  }
}

TEST(UtilityBasedTest, SpaanWorkedExampleWithThreeAgentsLeavesM2Unfilled) {
  TeamHarness team(spaan_example());
  place_spaan_agents(team);
  team.set_active({2, 3, 4});
  team.run(0.05);
  // r4 is the best at m2, but m2 is the least important role and |N| = 3: it takes the second
  // m4 instead, and m2 goes unfilled.
  EXPECT_EQ(team.roles(), (Roles{-1, kM1, kM4, kM4}));
}

TEST(UtilityBasedTest, AgentThatHearsNobodyTakesTheMostImportantRole) {
  // Spaan et al.'s Fig. 1 at t = 131: Caspar has not heard from Ronald for a while, believes it
  // is the only active member and takes the strategy's most important role.
  TeamHarness team(spaan_example());
  place_spaan_agents(team);
  team.run(0.05);
  team.isolate(3);
  team.run(1.1);
  EXPECT_EQ(team.out(3).role, kM1);
  // The other three, not hearing r3 either, assign M' among themselves: m1 r2, m4 r1, m4 r4.
  EXPECT_EQ(team.roles(), (Roles{kM4, kM1, kM1, kM4}));
}

TEST(UtilityBasedTest, ReportsItsUtilityForEveryRoleOfThePlaybook) {
  TeamHarness team(spaan_example());
  place_spaan_agents(team);
  team.tick();
  const std::vector<double> expected{-1.0, -0.2, 2.0, -2.0};  // robot 2: m1, m2, m3, m4
  EXPECT_EQ(team.out(2).utilities, expected);
}

// A robot that will not report this step computes only the utilities its own assignment reads:
// the same assignment, the rest NaN.
TEST(UtilityBasedTest, WithoutAReportOnlyTheUtilitiesTheAssignmentReadsAreComputed) {
  const ir::Playbook playbook = spaan_example();
  std::vector<double> reported;
  for (const bool report : {true, false}) {
    SCOPED_TRACE(report);
    const auto coordinator = Coordinator::make(playbook, 2, CoordinatorOptions{});
    ir::PredicateEvaluator evaluator(playbook);
    ir::TeamFeatures team;
    evaluator.update(team, 0);
    const std::vector<int> active{1, 2, 3, 4};
    CoordinationInput input;
    input.now = 0;
    input.active = active;
    input.team = team;
    input.self.time_to_ball = 1.0;
    input.self.position = {-2.0, -0.2};
    input.report_utilities = report;
    const CoordinationOutput out = coordinator->step(input, evaluator);
    EXPECT_EQ(out.role, kM1);  // it hears nobody: the most important role
    ASSERT_EQ(out.utilities.size(), 4u);
    EXPECT_EQ(out.utilities[kM1], -1.0);
    if (report) {
      reported.assign(out.utilities.begin(), out.utilities.end());
    } else {
      for (std::int32_t m : {kM2, 2, kM4}) EXPECT_TRUE(std::isnan(out.utilities[m])) << m;
    }
  }
  EXPECT_EQ(reported, (std::vector<double>{-1.0, -0.2, 2.0, -2.0}));
}

// Clockwork Orange: roles by index, plays by index.
constexpr std::int32_t kGoalkeeper = 0, kPassiveDefend = 1, kActiveDefend = 2, kInterceptBall = 3,
                       kAttackWithBall = 4, kAttackWithoutBall = 5;
constexpr std::int32_t kAttack = 0, kDefend = 1, kIntercept = 2;

void set_possession(TeamHarness& team, ir::PossessionValue possession) {
  team.change_beliefs([&](ir::TeamFeatures& belief) { belief.possession = possession; });
}

// Robot 1 is the fastest to the ball (time r), yet FIXED as Goalkeeper; 2..4 stand at x = -0.5,
// 0.5, 1.5.
TEST(UtilityBasedTest, FixedGoalkeeperIsNeverAssignedAndTheFieldPlayersShareMPrime) {
  TeamHarness team(clockwork_orange(false));
  set_possession(team, ir::PossessionValue::Theirs);
  team.run(0.05);
  // Defend = [ActiveDefend, PassiveDefend, ActiveDefend]: AD to the fastest field player (r2),
  // PD to the one of the rest nearest our goal (r3), AD to r4.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kActiveDefend, kPassiveDefend, kActiveDefend}));
  // Two field players: the first two roles of M'.
  team.set_active({1, 2, 4});
  team.run(0.05);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kActiveDefend, -1, kPassiveDefend}));
}

TEST(UtilityBasedTest, ClockworkOrange2002LeavesDefendOnlyByWinningTheBall) {
  TeamHarness team(clockwork_orange(true));
  set_possession(team, ir::PossessionValue::Theirs);
  team.run(0.05);
  for (int r = 1; r <= 4; ++r) ASSERT_EQ(team.out(r).play, kDefend);
  const Roles defending = team.roles();
  set_possession(team, ir::PossessionValue::None);
  team.tick();
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).play, kDefend) << "robot " << r;
    ASSERT_TRUE(team.out(r).has(EventKind::ForbidHeld)) << "robot " << r;
  }
  EXPECT_EQ(team.out(2).events[0],
            (CoordinationEvent{EventKind::ForbidHeld, Reason::Forbidden, kDefend, kIntercept}));
  team.run(1.0);
  // Still defending, reported once, not every tick.
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).play, kDefend);
    EXPECT_TRUE(team.out(r).events.empty());
  }
  EXPECT_EQ(team.roles(), defending);
  set_possession(team, ir::PossessionValue::Ours);
  team.run(0.05);
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kAttack);
  // Attack = [AttackWithBall, PassiveDefend, AttackWithoutBall].
  EXPECT_EQ(team.roles(),
            (Roles{kGoalkeeper, kAttackWithBall, kPassiveDefend, kAttackWithoutBall}));
}

TEST(UtilityBasedTest, ClockworkOrange2001SwitchesFromDefendToIntercept) {
  TeamHarness team(clockwork_orange(false));
  set_possession(team, ir::PossessionValue::Theirs);
  team.run(0.05);
  set_possession(team, ir::PossessionValue::None);
  team.tick();
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).play, kIntercept);
    EXPECT_FALSE(team.out(r).has(EventKind::ForbidHeld));
  }
  ASSERT_FALSE(team.out(2).events.empty());
  EXPECT_EQ(team.out(2).events[0].reason, Reason::NoLongerApplicable);
  team.tick();
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kInterceptBall, kPassiveDefend, kInterceptBall}));
}

TEST(UtilityBasedTest, ForcedPlayRunsOnEveryRobotUntilItEnds) {
  TeamHarness team(clockwork_orange(false));
  team.run(0.05);
  for (int r = 1; r <= 4; ++r) team.coordinator(r).force_play(kDefend, team.now() + 1);
  team.run(0.5);
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kDefend);
  team.run(1.0);
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kIntercept);
}

}  // namespace
}  // namespace huddle::sim::coord
