#include "sim/coord/play_weights.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace huddle::sim::coord {

PlayWeights::PlayWeights(const ir::Playbook& playbook) {
  values_.reserve(playbook.plays.size());
  for (const ir::Play& play : playbook.plays) values_.push_back(play.weight);
}

bool PlayWeights::update(const ir::Adaptation& adaptation, std::int32_t play, double reward,
                         double probability) {
  if (!adaptation.enabled || frozen_ || play < 0 ||
      static_cast<std::size_t>(play) >= values_.size()) {
    return false;
  }
  // Exp3 divides by the probability the play was drawn with, so that a play drawn rarely is not
  // learnt about more slowly than one drawn often (an unbiased estimate of its reward).
  double exponent = adaptation.rate * reward;
  if (adaptation.rule == ir::UpdateRule::Exp3 && probability > 0) exponent /= probability;
  // Only the ratios of the weights matter to a draw (and to Fig. 3's comparisons), so the update
  // moves weight between the plays and keeps their sum: without that, a team that scores with
  // every play would push every weight to the upper bound, where they are equal again.
  double before = 0;
  for (double w : values_) before += w;
  values_[static_cast<std::size_t>(play)] *= std::exp(exponent);
  double after = 0;
  for (double w : values_) after += w;
  const double scale = after > 0 ? before / after : 1;
  for (double& w : values_) {
    w = std::clamp(w * scale, adaptation.min_weight, adaptation.max_weight);
  }
  ++version_;
  return true;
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
