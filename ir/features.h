// The world features an expression can read, and the possession constants: the single table of
// their names, types and kinds. The semantic phase resolves names in expressions with it, the
// JSON writer and loader spell features with it, and docs/ir.md lists it. No JSON here.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "ir/ir.h"

namespace huddle::ir {

// How a feature's value changes during a match. The compiler warns about a comparison on a
// Continuous feature without HYSTERESIS or HOLD, because such a comparison can flip every tick.
enum class Variation : std::uint8_t {
  Discrete,    // changes in steps (scores, half, robot counts, possession) or never (field size)
  Monotone,    // changes continuously but in one direction only (the clocks): cannot oscillate
  Continuous,  // changes continuously both ways (positions, times to the ball)
};

struct FeatureInfo {
  Feature feature;
  std::string_view name;  // as written in the playbook language and in the IR's JSON: "ball.x"
  ValueType type;
  bool robot_only;  // describes the robot whose utility is computed: only allowed in a UTILITY
  Variation variation;
  std::string_view meaning;  // one line for a reader: docs/language.md's "Meaning" column
};

// Every feature, in the order of the Feature enumeration.
std::span<const FeatureInfo> all_features();
const FeatureInfo& info(Feature feature);  // `feature` must be one of the enumerators
bool is_valid(Feature feature);            // false for a value outside the enumeration
// nullptr when no feature has that name. Names are case-sensitive.
const FeatureInfo* find_feature(std::string_view name);
std::string_view name(Feature feature);  // "?" for a value outside the enumeration

std::string_view name(Variation variation);  // "discrete", "monotone", "continuous"

struct PossessionInfo {
  PossessionValue value;
  std::string_view name;  // "none", "ours", "theirs": the constants `possession` compares with
};

// Every possession value, in the order of the PossessionValue enumeration.
std::span<const PossessionInfo> all_possession_values();
const PossessionInfo* find_possession(std::string_view name);
std::string_view name(PossessionValue value);  // "?" for a value outside the enumeration
bool is_valid(PossessionValue value);

}  // namespace huddle::ir
