#include "sim/coord/coordinator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ir/validate.h"
#include "sim/coord/greedy.h"
#include "sim/coord/play_based.h"
#include "sim/coord/utility_based.h"

namespace huddle::sim::coord {
namespace {

const ir::Playbook& checked(const ir::Playbook& playbook) {
  const std::vector<ir::IrError> errors = ir::validate(playbook);
  if (!errors.empty()) {
    throw std::invalid_argument("coordinator: invalid playbook: " + errors.front().to_string());
  }
  return playbook;
}

void check_options(const CoordinatorOptions& options) {
  if (!std::isfinite(options.broadcast_period) || options.broadcast_period < 0) {
    throw std::invalid_argument("coordinator: broadcast_period must be a finite number >= 0");
  }
  if (options.greedy_hysteresis &&
      (!std::isfinite(*options.greedy_hysteresis) || *options.greedy_hysteresis < 0)) {
    throw std::invalid_argument("coordinator: greedy_hysteresis must be a finite number >= 0");
  }
}

}  // namespace

std::unique_ptr<Coordinator> Coordinator::make(const ir::Playbook& playbook, int self,
                                               const CoordinatorOptions& options) {
  return make(std::make_shared<const ir::Playbook>(playbook), self, options);
}

std::unique_ptr<Coordinator> Coordinator::make(std::shared_ptr<const ir::Playbook> shared, int self,
                                               const CoordinatorOptions& options) {
  if (!shared) throw std::invalid_argument("coordinator: no playbook");
  const ir::Playbook& playbook = checked(*shared);
  check_options(options);
  if (self < 1 || self > playbook.team_size) {
    throw std::invalid_argument("coordinator: robot " + std::to_string(self) +
                                " is not in the team (1.." + std::to_string(playbook.team_size) +
                                ")");
  }
  switch (options.scheme.value_or(playbook.scheme)) {
    case ir::Scheme::PlayBased:
      return std::make_unique<PlayBasedCoordinator>(std::move(shared), self, options);
    case ir::Scheme::UtilityBased:
      return std::make_unique<UtilityBasedCoordinator>(std::move(shared), self, options);
    case ir::Scheme::Greedy:
      return std::make_unique<GreedyCoordinator>(std::move(shared), self, options);
  }
  throw std::invalid_argument("coordinator: unknown coordination scheme");
}

Coordinator::Coordinator(std::shared_ptr<const ir::Playbook> playbook, int self, ir::Scheme scheme,
                         const CoordinatorOptions& options)
    : playbook_(std::move(playbook)),
      self_(self),
      scheme_(scheme),
      options_(options),
      selector_(*playbook_),
      weights_(*playbook_),
      outcomes_(*playbook_),
      draws_(options.seed) {
  fixed_role_.fill(-1);
  for (const ir::Fixed& fixed : playbook_->fixed) {
    fixed_role_[static_cast<std::size_t>(fixed.robot)] = fixed.role;
    fixed_.insert(fixed.robot);
  }
}

CoordinationOutput Coordinator::step(const CoordinationInput& input,
                                     ir::PredicateEvaluator& evaluator) {
  now_ = input.now;
  event_count_ = 0;
  broadcast_.reset();

  const int team_size = playbook_->team_size;
  active_ = RobotSet::of(input.active, team_size);
  assignable_ = active_ - fixed_;
  views_.fill(nullptr);
  heard_ = RobotSet();
  for (const TeammateView& view : input.teammates) {
    const int number = view.number;
    if (number < 1 || number > team_size || number == self_) continue;
    const TeammateView*& slot = views_[static_cast<std::size_t>(number)];
    if (slot == nullptr || view.last_heard > slot->last_heard) slot = &view;
  }
  for (int number = 1; number <= team_size; ++number) {
    const TeammateView* view = views_[static_cast<std::size_t>(number)];
    if (view != nullptr && active_.contains(number) &&
        now_ - view->last_heard <= playbook_->comm_timeout) {
      heard_.insert(number);
    }
  }
  self_features_ = input.self;
  self_features_.number = self_;

  run(input, evaluator);

  // The override's last step has run (see force_play).
  if (forced_play_ >= 0 && now_ >= forced_until_) forced_play_ = -1;

  CoordinationOutput output;
  output.play = play_;
  output.role = role_;
  output.fallback = fallback_;
  output.leader = leader_;
  output.broadcast = broadcast_;
  output.utilities = utilities_;
  output.events = std::span<const CoordinationEvent>(events_.data(), event_count_);
  return output;
}

void Coordinator::force_play(std::int32_t play, double until) {
  if (play < 0 || static_cast<std::size_t>(play) >= playbook_->plays.size()) {
    throw std::out_of_range("force_play: play index " + std::to_string(play) + " out of range (" +
                            std::to_string(playbook_->plays.size()) + " plays)");
  }
  forced_play_ = play;
  forced_until_ = until;
}

void Coordinator::release_play() { forced_play_ = -1; }

void Coordinator::set_weights(std::shared_ptr<const ir::Playbook> reweighted) {
  playbook_ = std::move(reweighted);
  reset_weights();
}

void Coordinator::reset_weights() { weights_.set(declared_weights(*playbook_)); }

const ir::RobotFeatures* Coordinator::features_of(int number) const {
  if (number == self_) return &self_features_;
  if (number < 1 || number > kMaxRobots) return nullptr;
  const TeammateView* view = views_[static_cast<std::size_t>(number)];
  return view != nullptr ? &view->features : nullptr;
}

void Coordinator::add_event(EventKind kind, Reason reason, std::int32_t from, std::int32_t to) {
  // A step changes each thing at most once, so this bound is never reached; dropping an event
  // beats writing past the array if a future scheme forgets that.
  if (event_count_ < events_.size()) events_[event_count_++] = {kind, reason, from, to};
}

void Coordinator::set_play(std::int32_t play, Reason reason) {
  if (play == play_) return;
  add_event(EventKind::PlayChanged, reason, play_, play);
  play_ = play;
}

void Coordinator::set_role(std::int32_t role, Reason reason) {
  if (role == role_) return;
  add_event(EventKind::RoleChanged, reason, role_, role);
  role_ = role;
}

void Coordinator::set_leader(int leader, Reason reason) {
  if (leader == leader_) return;
  add_event(EventKind::LeaderChanged, reason, leader_, leader);
  leader_ = leader;
}

void Coordinator::set_fallback(bool fallback, Reason reason, std::int32_t play) {
  if (fallback == fallback_) return;
  add_event(fallback ? EventKind::FallbackEntered : EventKind::FallbackLeft, reason, play_, play);
  fallback_ = fallback;
}

Selection Coordinator::select_play(const ir::PredicateEvaluator& evaluator, std::int32_t current,
                                   bool ended) {
  Selection selection;
  if (forced_play_ >= 0) {
    selection.play = forced_play_;
    selection.reason = Reason::Forced;
  } else if (playbook_->selection == ir::Selection::Weighted) {
    const bool stale = current >= 0 && current != playbook_->default_play &&
                       !evaluator.applicable(playbook_->plays[static_cast<std::size_t>(current)]);
    if (current < 0 || ended || stale) {
      selection =
          selector_.draw(*playbook_, weights_.values(), evaluator, current, draws_.uniform());
      if (stale) selection.reason = Reason::NoLongerApplicable;
    } else {
      selection.play = current;
    }
  } else {
    selection = selector_.select(*playbook_, weights_.values(), evaluator, current);
  }
  if (selection.blocked >= 0 && selection.blocked != forbid_blocked_) {
    add_event(EventKind::ForbidHeld, Reason::Forbidden, current, selection.blocked);
  }
  forbid_blocked_ = selection.blocked;
  return selection;
}

}  // namespace huddle::sim::coord
