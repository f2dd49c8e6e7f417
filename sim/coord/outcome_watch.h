// Which of a playbook's OUTCOME lines happened in a step, as one robot perceives the match: the
// game controller's score, its belief of the ball and of possession, its predicates. Every robot
// watches every step, so that a robot taking over as leader sees only what happens from then on,
// not an edge between what it saw long ago and now. Pure and allocation-free after construction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ir/eval.h"
#include "ir/ir.h"

namespace huddle::sim::coord {

class OutcomeWatch {
 public:
  explicit OutcomeWatch(const ir::Playbook& playbook);

  // The outcomes (indices into playbook.adaptation.outcomes, in its order) that happened since
  // the previous step. Goals count in every phase (a goal stops play at once); the others only
  // while play runs and play ran at the previous step too, so the placements of a restart are
  // no crossing of the centre line. `timed_out`: the play being run has just run its DURATION.
  // The first step only records what it sees. Valid until the next call.
  std::span<const std::int32_t> step(const ir::Playbook& playbook, const ir::TeamFeatures& team,
                                     const ir::PredicateEvaluator& predicates, bool playing,
                                     bool timed_out);

 private:
  bool started_ = false;
  bool was_playing_ = false;
  int our_score_ = 0;
  int their_score_ = 0;
  bool ball_in_their_half_ = false;
  ir::PossessionValue possession_ = ir::PossessionValue::None;
  std::vector<std::uint8_t> predicate_was_true_;  // per outcome; unused but for Predicate ones
  std::vector<std::int32_t> happened_;            // reserved for every outcome
};

}  // namespace huddle::sim::coord
