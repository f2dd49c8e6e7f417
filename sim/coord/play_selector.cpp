#include "sim/coord/play_selector.h"

#include <cstddef>

namespace huddle::sim::coord {

PlaySelector::PlaySelector(const ir::Playbook& playbook)
    : plays_(playbook.plays.size()), forbidden_(plays_ * plays_, 0) {
  for (const ir::Forbid& forbid : playbook.forbidden) {
    forbidden_[static_cast<std::size_t>(forbid.from) * plays_ +
               static_cast<std::size_t>(forbid.to)] = 1;
  }
}

bool PlaySelector::forbidden(std::int32_t from, std::int32_t to) const {
  if (from < 0 || to < 0 || static_cast<std::size_t>(from) >= plays_ ||
      static_cast<std::size_t>(to) >= plays_) {
    return false;
  }
  return forbidden_[static_cast<std::size_t>(from) * plays_ + static_cast<std::size_t>(to)] != 0;
}

Selection PlaySelector::select(const ir::Playbook& playbook, std::span<const double> weights,
                               const ir::PredicateEvaluator& predicates,
                               std::int32_t current) const {
  const std::int32_t fallback = playbook.default_play;
  const auto weight = [&](std::int32_t play) { return weights[static_cast<std::size_t>(play)]; };

  // Fig. 3 as printed, and Fig. 3 with the current play's FORBIDs, in one pass.
  std::int32_t plain = fallback;
  double plain_weight = weight(fallback);
  std::int32_t best = forbidden(current, fallback) ? current : fallback;
  double best_weight = weight(best);
  for (std::size_t p = 0; p < plays_; ++p) {
    const double play_weight = weights[p];
    const bool beats_plain = play_weight > plain_weight;
    const bool beats_best = play_weight > best_weight;
    if (!beats_plain && !beats_best) continue;
    if (!predicates.applicable(playbook.plays[p])) continue;
    const auto index = static_cast<std::int32_t>(p);
    if (beats_plain) {
      plain = index;
      plain_weight = play_weight;
    }
    if (beats_best && !forbidden(current, index)) {
      best = index;
      best_weight = play_weight;
    }
  }

  Selection selection;
  selection.play = best;
  if (plain != best && forbidden(current, plain)) selection.blocked = plain;
  if (best != current && current >= 0 && current != fallback &&
      !predicates.applicable(playbook.plays[static_cast<std::size_t>(current)])) {
    selection.reason = Reason::NoLongerApplicable;
  }
  return selection;
}

Selection PlaySelector::draw(const ir::Playbook& playbook, std::span<const double> weights,
                             const ir::PredicateEvaluator& predicates, std::int32_t current,
                             double u) const {
  const std::int32_t start =
      forbidden(current, playbook.default_play) ? current : playbook.default_play;
  const auto candidate = [&](std::size_t p) {
    const auto index = static_cast<std::int32_t>(p);
    if (index == start) return true;
    return index != playbook.default_play && !forbidden(current, index) &&
           predicates.applicable(playbook.plays[p]);
  };
  // Two passes over the plays, the total then the choice, so the draw needs no memory.
  double total = 0;
  for (std::size_t p = 0; p < plays_; ++p) {
    if (weights[p] > 0 && candidate(p)) total += weights[p];
  }
  Selection selection;
  selection.play = start;
  selection.reason = Reason::Drawn;
  if (total <= 0) return selection;
  const double target = u * total;
  double cumulative = 0;
  selection.probabilities.assign(plays_, 0);
  bool chosen = false;
  for (std::size_t p = 0; p < plays_; ++p) {
    if (weights[p] <= 0 || !candidate(p)) continue;
    cumulative += weights[p];
    selection.probabilities[p] = weights[p] / total;
    // Every candidate is the choice until one is chosen: rounding can leave u * total at the
    // very end, and then the last candidate is.
    if (!chosen) selection.play = static_cast<std::int32_t>(p);
    chosen = chosen || target < cumulative;
  }
  return selection;
}

}  // namespace huddle::sim::coord
