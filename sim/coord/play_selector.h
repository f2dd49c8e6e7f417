// The play selector: McMillen & Veloso's SELECT_PLAY (Fig. 3) with Spaan et al.'s forbidden
// transitions (§5, "moving from Defend to Intercept was forbidden"). Runs every tick on the
// leader (play-based scheme) or on every robot (utility-based scheme), on the predicate values of
// that robot's own PredicateEvaluator. No allocation after construction, no strings.
#pragma once

#include <cstdint>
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
};

class PlaySelector {
 public:
  // Indexes the playbook's FORBID pairs; the playbook must be valid (ir::validate).
  explicit PlaySelector(const ir::Playbook& playbook);

  // Whether FORBID `from -> to` is declared.
  bool forbidden(std::int32_t from, std::int32_t to) const;

  // SELECT_PLAY of Fig. 3 for a team currently running `current` (-1: none yet), on `predicates`
  // (updated by the agent for this tick); `playbook` is the one given to the constructor.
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
  Selection select(const ir::Playbook& playbook, const ir::PredicateEvaluator& predicates,
                   std::int32_t current) const;

 private:
  std::size_t plays_ = 0;
  std::vector<std::uint8_t> forbidden_;  // plays_ x plays_, row = from
};

}  // namespace huddle::sim::coord
