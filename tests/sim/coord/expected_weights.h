// The weights ADAPT's update should give, computed independently of sim/coord/play_weights.cpp
// from docs/language.md's rule: the play's weight times `factor`, every weight rescaled to the
// sum before, each clamped to [min, max].
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace huddle::sim::testing {

inline std::vector<double> expected_update(std::vector<double> weights, std::size_t play,
                                           double factor, double min, double max) {
  double before = 0;
  for (double w : weights) before += w;
  weights[play] *= factor;
  double after = 0;
  for (double w : weights) after += w;
  const double scale = before / after;  // the one rounding order, so results compare exactly
  for (double& w : weights) w = std::clamp(w * scale, min, max);
  return weights;
}

}  // namespace huddle::sim::testing
