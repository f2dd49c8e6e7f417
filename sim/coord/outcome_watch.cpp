#include "sim/coord/outcome_watch.h"

#include <cstddef>

namespace huddle::sim::coord {

OutcomeWatch::OutcomeWatch(const ir::Playbook& playbook)
    : predicate_was_true_(playbook.adaptation.outcomes.size(), 0) {
  happened_.reserve(playbook.adaptation.outcomes.size());
}

std::span<const std::int32_t> OutcomeWatch::step(const ir::Playbook& playbook,
                                                 const ir::TeamFeatures& team,
                                                 const ir::PredicateEvaluator& predicates,
                                                 bool playing, bool timed_out) {
  happened_.clear();
  const std::vector<ir::Outcome>& outcomes = playbook.adaptation.outcomes;
  const bool in_their_half = team.ball.x > 0;  // team frame: their goal at positive x
  const bool watching = started_ && playing && was_playing_;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const ir::Outcome& outcome = outcomes[i];
    bool seen = false;
    switch (outcome.kind) {
      case ir::OutcomeKind::GoalFor:
        seen = started_ && team.our_score > our_score_;
        break;
      case ir::OutcomeKind::GoalAgainst:
        seen = started_ && team.their_score > their_score_;
        break;
      case ir::OutcomeKind::TheirHalf:
        seen = watching && in_their_half && !ball_in_their_half_;
        break;
      case ir::OutcomeKind::PossessionWon:
        seen = watching && team.possession == ir::PossessionValue::Ours &&
               possession_ != ir::PossessionValue::Ours;
        break;
      case ir::OutcomeKind::PossessionLost:
        seen = watching && team.possession == ir::PossessionValue::Theirs &&
               possession_ == ir::PossessionValue::Ours;
        break;
      case ir::OutcomeKind::Timeout:
        seen = playing && timed_out;
        break;
      case ir::OutcomeKind::Predicate: {
        const bool now_true = predicates.value(outcome.predicate);
        seen = watching && now_true && predicate_was_true_[i] == 0;
        predicate_was_true_[i] = now_true ? 1 : 0;
        break;
      }
    }
    if (seen) happened_.push_back(static_cast<std::int32_t>(i));
  }
  started_ = true;
  was_playing_ = playing;
  our_score_ = team.our_score;
  their_score_ = team.their_score;
  ball_in_their_half_ = in_their_half;
  possession_ = team.possession;
  return happened_;
}

}  // namespace huddle::sim::coord
