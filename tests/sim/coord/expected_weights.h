// The weights ADAPT's update should give, computed independently of sim/coord/play_weights.cpp
// from docs/language.md's rule: each weight times its factor, then every weight w becomes
// clamp(w * s, min, max) for the one scale s that keeps their sum what it was before (found
// here by bisection, where the update rescales round by round; compare to within 1e-12).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace huddle::sim::testing {

inline std::vector<double> expected_update(std::vector<double> weights,
                                           const std::vector<double>& factors, double min,
                                           double max) {
  double before = 0;
  for (double w : weights) before += w;
  for (std::size_t p = 0; p < weights.size(); ++p) weights[p] *= factors[p];
  const auto bounded_sum = [&](double s) {
    double sum = 0;
    for (double w : weights) sum += std::clamp(w * s, min, max);
    return sum;
  };
  double low = 0;
  double high = 1;
  while (bounded_sum(high) < before && high < 1e300) high *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = (low + high) / 2;
    (bounded_sum(mid) < before ? low : high) = mid;
  }
  for (double& w : weights) w = std::clamp(w * high, min, max);
  return weights;
}

// Only `play`'s weight times `factor` (hedge, exp3).
inline std::vector<double> expected_update(const std::vector<double>& weights, std::size_t play,
                                           double factor, double min, double max) {
  std::vector<double> factors(weights.size(), 1);
  factors[play] = factor;
  return expected_update(weights, factors, min, max);
}

}  // namespace huddle::sim::testing
