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

Selection PlaySelector::select(const ir::Playbook& playbook,
                               const ir::PredicateEvaluator& predicates,
                               std::int32_t current) const {
  const std::int32_t fallback = playbook.default_play;
  const auto weight = [&](std::int32_t play) {
    return playbook.plays[static_cast<std::size_t>(play)].weight;
  };

  // Fig. 3 as printed, and Fig. 3 with the current play's FORBIDs, in one pass.
  std::int32_t plain = fallback;
  double plain_weight = weight(fallback);
  std::int32_t best = forbidden(current, fallback) ? current : fallback;
  double best_weight = weight(best);
  for (std::size_t p = 0; p < plays_; ++p) {
    const ir::Play& play = playbook.plays[p];
    const bool beats_plain = play.weight > plain_weight;
    const bool beats_best = play.weight > best_weight;
    if (!beats_plain && !beats_best) continue;
    if (!predicates.applicable(play)) continue;
    const auto index = static_cast<std::int32_t>(p);
    if (beats_plain) {
      plain = index;
      plain_weight = play.weight;
    }
    if (beats_best && !forbidden(current, index)) {
      best = index;
      best_weight = play.weight;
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

}  // namespace huddle::sim::coord
