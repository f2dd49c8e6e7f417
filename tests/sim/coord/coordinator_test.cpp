#include "sim/coord/coordinator.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "sim/coord/robot_set.h"
#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

TEST(CoordinatorTest, MakeRunsThePlaybooksSchemeUnlessTheOptionsNameAnother) {
  const ir::Playbook playbook = testing::clockwork_orange(false);
  EXPECT_EQ(Coordinator::make(playbook, 2)->scheme(), ir::Scheme::UtilityBased);
  CoordinatorOptions options;
  options.scheme = ir::Scheme::PlayBased;
  const auto coordinator = Coordinator::make(playbook, 2, options);
  EXPECT_EQ(coordinator->scheme(), ir::Scheme::PlayBased);
  EXPECT_EQ(coordinator->self(), 2);
}

TEST(CoordinatorTest, MakeRefusesWhatIsNotACoordinator) {
  const ir::Playbook playbook = testing::legged();
  EXPECT_THROW(Coordinator::make(playbook, 0), std::invalid_argument);
  EXPECT_THROW(Coordinator::make(playbook, 5), std::invalid_argument);
  CoordinatorOptions options;
  options.broadcast_period = -1;
  EXPECT_THROW(Coordinator::make(playbook, 1, options), std::invalid_argument);
  ir::Playbook broken = playbook;
  broken.default_play = 9;
  EXPECT_THROW(Coordinator::make(broken, 1), std::invalid_argument);
}

TEST(CoordinatorTest, IgnoresGarbledTeamListsAndTeammateEntries) {
  const ir::Playbook playbook = testing::legged();
  auto coordinator = Coordinator::make(playbook, 2);
  ir::PredicateEvaluator evaluator(playbook);
  const std::vector<int> active{2, 2, 0, 7, 1, 3, 4, -1};
  std::vector<TeammateView> views{
      {2, 0.0, {}, {}}, {9, 0.0, {}, {}}, {1, 0.0, {}, {}}, {3, 0.0, {}, {}}, {4, 0.0, {}, {}}};
  CoordinationInput input;
  input.active = active;
  input.teammates = views;
  evaluator.update(input.team, 0);
  const CoordinationOutput out = coordinator->step(input, evaluator);
  // Robots 1..4 on the field once each, robot 1 heard: robot 2 follows, and with no broadcast
  // yet falls back to rank 2 of Balanced ROLES 4 (Defender).
  EXPECT_TRUE(out.fallback);
  EXPECT_EQ(out.role, 1);
}

TEST(RobotSetTest, CountsRanksAndIteratesInNumberOrder) {
  const std::vector<int> numbers{4, 1, 9, 4, 0, 3};
  const RobotSet set = RobotSet::of(numbers, 4);
  EXPECT_EQ(set.size(), 3);
  EXPECT_EQ(set.lowest(), 1);
  EXPECT_EQ(set.rank(3), 1);
  EXPECT_EQ(set.rank(4), 2);
  std::vector<int> members;
  for (int number : set) members.push_back(number);
  EXPECT_EQ(members, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ((set - RobotSet::team(3)).lowest(), 4);
  EXPECT_EQ(RobotSet().lowest(), -1);
  EXPECT_TRUE(RobotSet::team(11).contains(11));
}

}  // namespace
}  // namespace huddle::sim::coord
