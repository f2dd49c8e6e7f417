#include "sim/coord/play_weights.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace huddle::sim::coord {

std::vector<double> declared_weights(const ir::Playbook& playbook) {
  std::vector<double> weights;
  weights.reserve(playbook.plays.size());
  for (const ir::Play& play : playbook.plays) weights.push_back(play.weight);
  return weights;
}

PlayWeights::PlayWeights(const ir::Playbook& playbook) : values_(declared_weights(playbook)) {}

bool PlayWeights::update(const ir::Adaptation& adaptation, std::int32_t play, double reward,
                         std::span<const double> drawn_with) {
  if (!adaptation.enabled || frozen_ || play < 0 ||
      static_cast<std::size_t>(play) >= values_.size()) {
    return false;
  }
  const auto p = static_cast<std::size_t>(play);
  const bool drawn = drawn_with.size() == values_.size();
  // Only the ratios of the weights matter to a draw (and to Fig. 3's comparisons), so the update
  // moves weight between the plays and keeps their sum: without that, a team that scores with
  // every play would push every weight to the upper bound, where they are equal again.
  double before = 0;
  for (double w : values_) before += w;
  switch (adaptation.rule) {
    case ir::UpdateRule::Hedge:
      values_[p] *= std::exp(adaptation.rate * reward);
      break;
    case ir::UpdateRule::Exp3: {
      // Divided by the probability the play was drawn with, so that a play drawn rarely is not
      // learnt about more slowly than one drawn often (an unbiased estimate of its reward).
      const double probability = drawn && drawn_with[p] > 0 ? drawn_with[p] : 1;
      values_[p] *= std::exp(adaptation.rate * reward / probability);
      break;
    }
    case ir::UpdateRule::Gradient:
      // The gradient of log P(play) for a draw by weight is 1 - P on the play's log-weight and
      // -P(q) on every other candidate q's: in expectation the update climbs the expected
      // reward of a draw, with steps of at most RATE * |reward|, where exp3's grow as 1 / P.
      // A play that was not drawn was not the draw's choice, and teaches nothing.
      if (!drawn) break;
      for (std::size_t q = 0; q < values_.size(); ++q) {
        const double score = (q == p ? 1.0 : 0.0) - drawn_with[q];
        values_[q] *= std::exp(adaptation.rate * reward * score);
      }
      break;
  }
  keep_sum_within_bounds(adaptation, before);
  ++version_;
  return true;
}

void PlayWeights::keep_sum_within_bounds(const ir::Adaptation& adaptation, double sum) {
  // Every weight w becomes clamp(w * s, min, max) for the one scale s that makes up the sum.
  // Clamping after a plain rescaling would let the sum creep up with every update that holds a
  // weight at the lower bound, and the bound would shrink to nothing beside the others. The
  // bounded sum is piecewise linear in s, bending where a weight reaches a bound: find the piece
  // that holds the sum, and s on it.
  double total = 0;
  for (double w : values_) total += w;
  if (total > 0) {
    // The common case, no weight at a bound: one plain rescaling (exact for a factor of 1).
    const double plain = sum / total;
    const bool within = std::all_of(values_.begin(), values_.end(), [&](double w) {
      return ir::within_bounds(adaptation, w * plain);
    });
    if (within) {
      for (double& w : values_) w *= plain;
      return;
    }
  }
  const double min = adaptation.min_weight;
  const double max = adaptation.max_weight;
  const auto bounded_sum = [&](double scale) {
    double sum_of_scaled = 0;
    for (double w : values_) sum_of_scaled += std::clamp(w * scale, min, max);
    return sum_of_scaled;
  };
  std::vector<double> bends;
  for (double w : values_) {
    if (w > 0) bends.insert(bends.end(), {min / w, max / w});
  }
  std::sort(bends.begin(), bends.end());
  double scale = bends.empty() ? 1 : bends.back();  // the sum beyond reach: every weight at max
  double previous = 0;
  double previous_sum = bounded_sum(0);
  for (double bend : bends) {
    const double bend_sum = bounded_sum(bend);
    if (bend_sum >= sum) {
      scale = bend_sum == previous_sum
                  ? bend
                  : previous + (sum - previous_sum) * (bend - previous) / (bend_sum - previous_sum);
      break;
    }
    previous = bend;
    previous_sum = bend_sum;
  }
  for (double& w : values_) w = std::clamp(w * scale, min, max);
}

void PlayWeights::set(std::span<const double> weights) {
  const std::size_t n = std::min(weights.size(), values_.size());
  std::copy_n(weights.begin(), n, values_.begin());
  ++version_;
}

void PlayWeights::adopt(std::span<const double> weights, std::uint32_t version) {
  if (version < version_) return;
  const std::size_t n = std::min(weights.size(), values_.size());
  std::copy_n(weights.begin(), n, values_.begin());
  version_ = version;
}

}  // namespace huddle::sim::coord
