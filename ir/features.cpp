#include "ir/features.h"

#include <array>
#include <cstddef>

namespace huddle::ir {
namespace {

using enum Feature;
using enum Variation;
using T = ValueType;

// In enumeration order, so that info(Feature) is an index; the static_assert below keeps it so.
// The meanings are docs/language.md's, for the language server's hover and completion.
// The goals are constant for a match like the field's size, hence Discrete.
constexpr std::array kFeatures = {
    FeatureInfo{Half, "half", T::Number, false, Discrete, "1 or 2"},
    FeatureInfo{TimeLeft, "timeLeft", T::Number, false, Monotone,
                "seconds left in the game (both halves)"},
    FeatureInfo{HalfTimeLeft, "halfTimeLeft", T::Number, false, Monotone,
                "seconds left in the current half"},
    FeatureInfo{OurScore, "ourScore", T::Number, false, Discrete, "our goals"},
    FeatureInfo{TheirScore, "theirScore", T::Number, false, Discrete, "their goals"},
    FeatureInfo{GoalDiff, "goalDiff", T::Number, false, Discrete, "`ourScore - theirScore`"},
    FeatureInfo{OurActive, "ourActive", T::Number, false, Discrete,
                "our robots on the field (not penalised, not crashed)"},
    FeatureInfo{TheirActive, "theirActive", T::Number, false, Discrete,
                "their robots on the field (not penalised, not crashed)"},
    FeatureInfo{Feature::Possession, "possession", T::Possession, false, Discrete,
                "who controls the ball (`ours`, `theirs`, `none`), as the world model has it"},
    FeatureInfo{BallX, "ball.x", T::Number, false, Continuous,
                "the ball's x, m (our goal line at -field.length / 2)"},
    FeatureInfo{BallY, "ball.y", T::Number, false, Continuous, "the ball's y, m"},
    FeatureInfo{FieldLength, "field.length", T::Number, false, Discrete,
                "goal line to goal line, m"},
    FeatureInfo{FieldWidth, "field.width", T::Number, false, Discrete, "touchline to touchline, m"},
    FeatureInfo{Ball, "ball", T::Point, false, Continuous, "the ball"},
    FeatureInfo{OurGoal, "ourGoal", T::Point, false, Discrete, "centre of our goal mouth"},
    FeatureInfo{TheirGoal, "theirGoal", T::Point, false, Discrete, "centre of their goal mouth"},
    FeatureInfo{SelfX, "self.x", T::Number, true, Continuous, "the robot's own x, m"},
    FeatureInfo{SelfY, "self.y", T::Number, true, Continuous, "the robot's own y, m"},
    FeatureInfo{SelfNumber, "self.number", T::Number, true, Discrete,
                "the robot's number, 1..TEAM"},
    FeatureInfo{SelfHasBall, "self.hasBall", T::Boolean, true, Discrete,
                "the robot controls the ball"},
    FeatureInfo{SelfHoldsRole, "self.holdsRole", T::Boolean, true, Discrete,
                "the robot already holds the role being assigned"},
    FeatureInfo{TimeToBall, "timeToBall", T::Number, true, Continuous,
                "the robot's estimate of its time to reach the ball, s"},
    FeatureInfo{Self, "self", T::Point, true, Continuous, "the robot's own position"},
};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < kFeatures.size(); ++i) {
    if (static_cast<std::size_t>(kFeatures[i].feature) != i) return false;
  }
  return static_cast<std::size_t>(Self) + 1 == kFeatures.size();
}
static_assert(in_enum_order(), "kFeatures must list every Feature in enumeration order");

constexpr std::array kPossessions = {
    PossessionInfo{PossessionValue::None, "none"},
    PossessionInfo{PossessionValue::Ours, "ours"},
    PossessionInfo{PossessionValue::Theirs, "theirs"},
};
static_assert(static_cast<std::size_t>(PossessionValue::Theirs) + 1 == kPossessions.size());

}  // namespace

std::span<const FeatureInfo> all_features() { return kFeatures; }

const FeatureInfo& info(Feature feature) { return kFeatures[static_cast<std::size_t>(feature)]; }

bool is_valid(Feature feature) { return static_cast<std::size_t>(feature) < kFeatures.size(); }

const FeatureInfo* find_feature(std::string_view name) {
  for (const FeatureInfo& feature : kFeatures) {
    if (feature.name == name) return &feature;
  }
  return nullptr;
}

std::string_view name(Feature feature) { return is_valid(feature) ? info(feature).name : "?"; }

std::string_view name(Variation variation) {
  switch (variation) {
    case Discrete:
      return "discrete";
    case Monotone:
      return "monotone";
    case Continuous:
      return "continuous";
  }
  return "?";
}

std::span<const PossessionInfo> all_possession_values() { return kPossessions; }

const PossessionInfo* find_possession(std::string_view name) {
  for (const PossessionInfo& possession : kPossessions) {
    if (possession.name == name) return &possession;
  }
  return nullptr;
}

bool is_valid(PossessionValue value) {
  return static_cast<std::size_t>(value) < kPossessions.size();
}

std::string_view name(PossessionValue value) {
  const auto index = static_cast<std::size_t>(value);
  return index < kPossessions.size() ? kPossessions[index].name : "?";
}

}  // namespace huddle::ir
