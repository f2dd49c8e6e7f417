#include "sim/coord/play_selector.h"

#include <gtest/gtest.h>

#include "ir/eval.h"
#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

using testing::clockwork_orange;
using testing::PlaybookBuilder;

ir::TeamFeatures with_possession(ir::PossessionValue possession) {
  ir::TeamFeatures team;
  team.possession = possession;
  team.field_length = 12;
  team.field_width = 8;
  return team;
}

// Selection after the evaluator has seen `team`.
Selection select(const ir::Playbook& playbook, const ir::TeamFeatures& team, std::int32_t current) {
  ir::PredicateEvaluator evaluator(playbook);
  evaluator.update(team, 0);
  std::vector<double> weights;
  for (const ir::Play& play : playbook.plays) weights.push_back(play.weight);
  return PlaySelector(playbook).select(playbook, weights, evaluator, current);
}

// Default D (weight 1) and an always-applicable play E of weight `e`.
ir::Playbook default_and_rival(double e) {
  PlaybookBuilder b(2, ir::Scheme::PlayBased);
  b.role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {}, {{"R"}, {"R", "R"}})
      .play_roles("E", e, {}, {{"R"}, {"R", "R"}})
      .default_play("D");
  return b.build();
}

TEST(PlaySelectorTest, ApplicablePlayOfTheDefaultsWeightNeverWins) {
  const ir::Playbook equal = default_and_rival(1);
  EXPECT_EQ(select(equal, {}, -1).play, 0);
  EXPECT_EQ(select(equal, {}, 0).play, 0);
  // The same play a hair heavier wins: the comparison is Fig. 3's strict `>`, not `>=`.
  const ir::Playbook heavier = default_and_rival(1.001);
  EXPECT_EQ(select(heavier, {}, 0).play, 1);
}

TEST(PlaySelectorTest, HeaviestApplicablePlayWinsAndTheFirstOfEqualWeights) {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.predicate("ours", testing::possession_is(ir::PossessionValue::Ours))
      .role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {}, {{"R"}})
      .play_roles("A", 2, {{"ours"}}, {{"R"}})
      .play_roles("B", 3, {{"!ours"}}, {{"R"}})
      .play_roles("C", 3, {{"!ours"}}, {{"R"}})
      .play_roles("Heavy", 5, {{"ours"}, {"!ours"}}, {{"R"}})
      .default_play("D");
  ir::Playbook playbook = b.build();
  // Heavy applies through either conjunction (a disjunction of APPLICABLE lines).
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::Ours), 0).play, 4);
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::None), 0).play, 4);
  playbook.plays[4].weight = 0;  // out of the race
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::Ours), 0).play, 1);
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::None), 0).play, 2);
}

TEST(PlaySelectorTest, ClockworkOrange2002StaysInDefendWhenTheBallIsLoose) {
  const ir::Playbook playbook = clockwork_orange(true);
  const std::int32_t attack = 0, defend = 1, intercept = 2;
  const Selection loose = select(playbook, with_possession(ir::PossessionValue::None), defend);
  EXPECT_EQ(loose.play, defend);
  EXPECT_EQ(loose.blocked, intercept);
  // Winning the ball is the way out: Attack outweighs Defend.
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::Ours), defend).play, attack);
  // Only the direct move is forbidden: from Attack the loose ball still means Intercept.
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::None), attack).play, intercept);
}

TEST(PlaySelectorTest, ClockworkOrange2001LeavesDefendForIntercept) {
  const ir::Playbook playbook = clockwork_orange(false);
  const Selection loose = select(playbook, with_possession(ir::PossessionValue::None), 1);
  EXPECT_EQ(loose.play, 2);
  EXPECT_EQ(loose.blocked, -1);
  EXPECT_EQ(loose.reason, Reason::NoLongerApplicable);
  EXPECT_EQ(select(playbook, with_possession(ir::PossessionValue::Ours), 2).reason,
            Reason::Selected);
}

TEST(PlaySelectorTest, ForbiddenHeavierPlayIsPassedOverForTheNextBest) {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {}, {{"R"}})
      .play_roles("Cur", 1.5, {}, {{"R"}})
      .play_roles("Mid", 2, {}, {{"R"}})
      .play_roles("Top", 3, {}, {{"R"}})
      .default_play("D")
      .forbid("Cur", "Top");
  const ir::Playbook playbook = b.build();
  const Selection from_cur = select(playbook, {}, 1);
  EXPECT_EQ(from_cur.play, 2);
  EXPECT_EQ(from_cur.blocked, 3);
  EXPECT_EQ(select(playbook, {}, 2).play, 3);  // from anywhere else Top wins
  EXPECT_TRUE(PlaySelector(playbook).forbidden(1, 3));
  EXPECT_FALSE(PlaySelector(playbook).forbidden(3, 1));
}

}  // namespace
}  // namespace huddle::sim::coord
