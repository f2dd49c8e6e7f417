#include "ir/features.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "ir/names.h"

namespace huddle::ir {
namespace {

TEST(FeaturesTest, EveryFeatureHasItsLanguageName) {
  const std::vector<std::string_view> expected = {
      "half",        "timeLeft",     "halfTimeLeft",   "ourScore",   "theirScore", "goalDiff",
      "ourActive",   "theirActive",  "possession",     "ball.x",     "ball.y",     "field.length",
      "field.width", "ball",         "ourGoal",        "theirGoal",  "self.x",     "self.y",
      "self.number", "self.hasBall", "self.holdsRole", "timeToBall", "self"};
  std::vector<std::string_view> names;
  for (const FeatureInfo& feature : all_features()) names.push_back(feature.name);
  EXPECT_EQ(names, expected);
}

TEST(FeaturesTest, FindFeatureInvertsName) {
  for (const FeatureInfo& feature : all_features()) {
    const FeatureInfo* found = find_feature(feature.name);
    ASSERT_NE(found, nullptr) << feature.name;
    EXPECT_EQ(found->feature, feature.feature);
    EXPECT_EQ(name(feature.feature), feature.name);
    EXPECT_EQ(&info(feature.feature), found);
  }
  EXPECT_EQ(find_feature("Ball.x"), nullptr);  // case-sensitive
  EXPECT_EQ(find_feature("ball.z"), nullptr);
  EXPECT_EQ(find_feature(""), nullptr);
}

TEST(FeaturesTest, RobotFeaturesAreTheRobotsOwn) {
  std::set<std::string_view> robot;
  for (const FeatureInfo& feature : all_features()) {
    if (feature.robot_only) robot.insert(feature.name);
  }
  EXPECT_EQ(robot, (std::set<std::string_view>{"self.x", "self.y", "self.number", "self.hasBall",
                                               "self.holdsRole", "timeToBall", "self"}));
}

TEST(FeaturesTest, VariationsSeparateWhatCanOscillate) {
  std::set<std::string_view> continuous;
  std::set<std::string_view> monotone;
  for (const FeatureInfo& feature : all_features()) {
    if (feature.variation == Variation::Continuous) continuous.insert(feature.name);
    if (feature.variation == Variation::Monotone) monotone.insert(feature.name);
  }
  EXPECT_EQ(continuous, (std::set<std::string_view>{"ball.x", "ball.y", "ball", "self.x", "self.y",
                                                    "self", "timeToBall"}));
  EXPECT_EQ(monotone, (std::set<std::string_view>{"timeLeft", "halfTimeLeft"}));
  EXPECT_EQ(info(Feature::FieldLength).variation, Variation::Discrete);
  EXPECT_EQ(name(Variation::Continuous), "continuous");
}

TEST(FeaturesTest, TypesFollowIrComments) {
  EXPECT_EQ(info(Feature::Possession).type, ValueType::Possession);
  EXPECT_EQ(info(Feature::SelfHasBall).type, ValueType::Boolean);
  EXPECT_EQ(info(Feature::SelfHoldsRole).type, ValueType::Boolean);
  for (Feature point : {Feature::Ball, Feature::OurGoal, Feature::TheirGoal, Feature::Self}) {
    EXPECT_EQ(info(point).type, ValueType::Point) << name(point);
  }
  EXPECT_EQ(info(Feature::TimeToBall).type, ValueType::Number);
}

TEST(FeaturesTest, PossessionConstants) {
  EXPECT_EQ(find_possession("ours")->value, PossessionValue::Ours);
  EXPECT_EQ(find_possession("theirs")->value, PossessionValue::Theirs);
  EXPECT_EQ(find_possession("none")->value, PossessionValue::None);
  EXPECT_EQ(find_possession("Ours"), nullptr);
  EXPECT_EQ(name(PossessionValue::Theirs), "theirs");
  EXPECT_EQ(all_possession_values().size(), 3u);
}

TEST(NamesTest, BehaviorsBySpelling) {
  const std::vector<std::string_view> expected = {"keep_goal", "defend",  "guard",
                                                  "support",   "roam",    "attack",
                                                  "intercept", "dribble", "advance"};
  std::vector<std::string_view> names;
  for (const auto& behavior : all_behaviors()) {
    names.push_back(behavior.name);
    EXPECT_EQ(find_behavior(behavior.name), behavior.value);
    EXPECT_EQ(name(behavior.value), behavior.name);
  }
  EXPECT_EQ(names, expected);
  EXPECT_FALSE(find_behavior("KeepGoal").has_value());
}

TEST(NamesTest, SchemesAsCoordinationSpellsThem) {
  EXPECT_EQ(find_scheme("plays"), Scheme::PlayBased);
  EXPECT_EQ(find_scheme("utility"), Scheme::UtilityBased);
  EXPECT_EQ(find_scheme("greedy"), Scheme::Greedy);
  EXPECT_FALSE(find_scheme("play_based").has_value());
  EXPECT_EQ(name(Scheme::UtilityBased), "utility");
  EXPECT_EQ(all_schemes().size(), 3u);
}

TEST(NamesTest, OpsHaveUniqueNamesAndTheirArity) {
  std::set<std::string_view> names;
  for (const OpInfo& op : all_ops()) {
    EXPECT_TRUE(names.insert(op.name).second) << op.name;
    EXPECT_EQ(find_op(op.name), &op);
    EXPECT_EQ(name(op.op), op.name);
  }
  EXPECT_EQ(info(Op::Lt).name, "lt");
  EXPECT_EQ(info(Op::Add).name, "add");
  EXPECT_EQ(info(Op::If).name, "if");
  EXPECT_EQ(info(Op::MakePoint).name, "point");
  EXPECT_EQ(info(Op::Clamp).arity, 3);
  EXPECT_EQ(info(Op::Not).arity, 1);
  EXPECT_EQ(info(Op::Feature).arity, 0);
  EXPECT_TRUE(info(Op::Ge).comparison);
  EXPECT_FALSE(info(Op::Eq).comparison);
  EXPECT_EQ(find_op("plus"), nullptr);
}

TEST(NamesTest, ValueTypesAndRoleForms) {
  EXPECT_EQ(find_value_type("possession"), ValueType::Possession);
  EXPECT_EQ(name(ValueType::Point), "point");
  EXPECT_EQ(find_role_form("order"), RoleForm::Order);
  EXPECT_EQ(name(RoleForm::Roles), "roles");
}

TEST(NamesTest, ValuesOutsideTheEnumerationsAreNamedQuestionMark) {
  EXPECT_EQ(name(static_cast<Behavior>(200)), "?");
  EXPECT_EQ(name(static_cast<Op>(200)), "?");
  EXPECT_EQ(name(static_cast<Feature>(200)), "?");
  EXPECT_EQ(name(static_cast<PossessionValue>(9)), "?");
  EXPECT_FALSE(is_valid(static_cast<Scheme>(3)));
  EXPECT_TRUE(is_valid(Scheme::Greedy));
  EXPECT_FALSE(is_valid(static_cast<Feature>(23)));
}

}  // namespace
}  // namespace huddle::ir
