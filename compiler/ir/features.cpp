#include "compiler/ir/features.h"

#include <array>
#include <cstddef>

namespace huddle::ir {
namespace {

using enum Feature;
using enum Variation;
using T = ValueType;

// In enumeration order, so that info(Feature) is an index; the static_assert below keeps it so.
// The goals are constant for a match like the field's size, hence Discrete.
constexpr std::array kFeatures = {
    FeatureInfo{Half, "half", T::Number, false, Discrete},
    FeatureInfo{TimeLeft, "timeLeft", T::Number, false, Monotone},
    FeatureInfo{HalfTimeLeft, "halfTimeLeft", T::Number, false, Monotone},
    FeatureInfo{OurScore, "ourScore", T::Number, false, Discrete},
    FeatureInfo{TheirScore, "theirScore", T::Number, false, Discrete},
    FeatureInfo{GoalDiff, "goalDiff", T::Number, false, Discrete},
    FeatureInfo{OurActive, "ourActive", T::Number, false, Discrete},
    FeatureInfo{TheirActive, "theirActive", T::Number, false, Discrete},
    FeatureInfo{Feature::Possession, "possession", T::Possession, false, Discrete},
    FeatureInfo{BallX, "ball.x", T::Number, false, Continuous},
    FeatureInfo{BallY, "ball.y", T::Number, false, Continuous},
    FeatureInfo{FieldLength, "field.length", T::Number, false, Discrete},
    FeatureInfo{FieldWidth, "field.width", T::Number, false, Discrete},
    FeatureInfo{Ball, "ball", T::Point, false, Continuous},
    FeatureInfo{OurGoal, "ourGoal", T::Point, false, Discrete},
    FeatureInfo{TheirGoal, "theirGoal", T::Point, false, Discrete},
    FeatureInfo{SelfX, "self.x", T::Number, true, Continuous},
    FeatureInfo{SelfY, "self.y", T::Number, true, Continuous},
    FeatureInfo{SelfNumber, "self.number", T::Number, true, Discrete},
    FeatureInfo{SelfHasBall, "self.hasBall", T::Boolean, true, Discrete},
    FeatureInfo{SelfHoldsRole, "self.holdsRole", T::Boolean, true, Discrete},
    FeatureInfo{TimeToBall, "timeToBall", T::Number, true, Continuous},
    FeatureInfo{Self, "self", T::Point, true, Continuous},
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
