// The play selector: McMillen & Veloso's SELECT_PLAY (Fig. 3) with Spaan et al.'s forbidden
// transitions (§5, "moving from Defend to Intercept was forbidden"). Runs every tick on the
// leader (play-based scheme) or on every robot (utility-based scheme), on the predicate values of
// that robot's own PredicateEvaluator. No allocation after construction, no strings.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ir/eval.h"
#include "ir/ir.h"
#include "sim/coord/events.h"

namespace huddle::sim::coord {

struct Selection {
  std::int32_t play = -1;  // the play the team should run
  // Why `play` differs from the current play (Selected, NoLongerApplicable); meaningless when it
  // does not differ.
  Reason reason = Reason::Selected;
  // When FORBID changed the outcome: the play Fig. 3 alone would have returned, which the
  // current play may not switch to directly. -1 otherwise.
  std::int32_t blocked = -1;
  // SELECTION weighted's draw: every play's probability in the draw that chose `play` (0 for
  // those that were not candidates), one per play; empty when `play` was not drawn.
  std::vector<double> probabilities;
};

class PlaySelector {
 public:
  // Indexes the playbook's FORBID pairs; the playbook must be valid (ir::validate).
  explicit PlaySelector(const ir::Playbook& playbook);

  // Whether FORBID `from -> to` is declared.
  bool forbidden(std::int32_t from, std::int32_t to) const;

  // SELECT_PLAY of Fig. 3 for a team currently running `current` (-1: none yet), on `predicates`
  // (updated by the agent for this tick); `playbook` is the one given to the constructor and
  // `weights` the plays' weights now (its WEIGHT lines, or what ADAPT or a coach made of them;
  // one per play).
  //
  //   BEST_PLAY <- D; BEST_WEIGHT <- WEIGHT(D)
  //   for each PLAY in P: if WEIGHT(PLAY) > BEST_WEIGHT and some APPLICABLE conjunction of PLAY
  //     holds: BEST_PLAY <- PLAY; BEST_WEIGHT <- WEIGHT(PLAY)
  //
  // The comparison is the paper's strict `>`: an applicable play of the default's weight never
  // wins, and among equal weights the first in the playbook does. The default play's own
  // APPLICABLE lines do not enter: it is where the search starts.
  //
  // FORBID a -> b, with a the current play, changes two things. The loop skips b. And if the
  // default play itself is forbidden after a, the current play takes the default's place at the
  // start (BEST_PLAY <- a, BEST_WEIGHT <- WEIGHT(a)), applicable or not: with Clockwork Orange
  // 2002's FORBID Defend -> Intercept the team leaves Defend only for an applicable play heavier
  // than Defend (Attack, on winning the ball), exactly the paper's "the team can only leave the
  // defensive team strategy by obtaining control over the ball".
  Selection select(const ir::Playbook& playbook, std::span<const double> weights,
                   const ir::PredicateEvaluator& predicates, std::int32_t current) const;

  // SELECTION weighted's draw, for a team whose play `current` has ended (-1: none yet): one of
  // the candidates with probability proportional to its weight, `u` uniform in [0, 1) choosing.
  // The candidates are Fig. 3's: the default play (or, when FORBID keeps `current` from it,
  // `current` itself) and every applicable play that `current` may switch to; a play of weight
  // <= 0 is never drawn, and when every candidate weighs <= 0 the starting one is returned, not
  // drawn (no probabilities).
  Selection draw(const ir::Playbook& playbook, std::span<const double> weights,
                 const ir::PredicateEvaluator& predicates, std::int32_t current, double u) const;

 private:
  std::size_t plays_ = 0;
  std::vector<std::uint8_t> forbidden_;  // plays_ x plays_, row = from
};

}  // namespace huddle::sim::coord
