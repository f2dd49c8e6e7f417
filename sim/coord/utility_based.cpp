#include "sim/coord/utility_based.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "sim/coord/allocation.h"

namespace huddle::sim::coord {
namespace {

constexpr double kUnknownUtility = -std::numeric_limits<double>::infinity();

}  // namespace

UtilityBasedCoordinator::UtilityBasedCoordinator(std::shared_ptr<const ir::Playbook> playbook,
                                                 int self, const CoordinatorOptions& options)
    : Coordinator(std::move(playbook), self, ir::Scheme::UtilityBased, options) {
  utilities_.assign(playbook_->roles.size(), 0.0);
  computed_.assign(playbook_->roles.size(), 0);
  previous_.fill(-1);
}

void UtilityBasedCoordinator::run(const CoordinationInput& input,
                                  ir::PredicateEvaluator& evaluator) {
  const std::int32_t current = play_;
  const Selection selection = select_play(evaluator, current);

  // F_m, with "continuing in the same role" (holds_role) for the role held now: for every role
  // when they are to be reported, else for the roles the assignment below reads, when it does.
  // A utility is a pure function of this step's features and predicate values (the evaluator
  // does not change during the step), so which are computed, and in what order, changes none.
  auto utility_of = [&](std::size_t m) {
    if (computed_[m] != 0) return utilities_[m];
    ir::RobotFeatures robot = self_features_;
    robot.holds_role = role_ == static_cast<std::int32_t>(m);
    utilities_[m] = evaluator.utility(playbook_->roles[m], input.team, robot);
    computed_[m] = 1;
    return utilities_[m];
  };
  std::fill(computed_.begin(), computed_.end(), std::uint8_t{0});
  if (input.report_utilities) {
    for (std::size_t m = 0; m < utilities_.size(); ++m) utility_of(m);
  } else {
    std::fill(utilities_.begin(), utilities_.end(), std::numeric_limits<double>::quiet_NaN());
  }

  RobotSet agents = heard_;
  agents.insert(self_);
  agents = agents & assignable_;

  std::int32_t role = -1;
  if (active_.contains(self_) && fixed_.contains(self_)) {
    role = fixed_role(self_);
  } else if (agents.contains(self_)) {
    const auto n = static_cast<std::size_t>(agents.size());
    std::size_t self_index = 0;
    std::size_t i = 0;
    for (int number : agents) {
      if (number == self_) self_index = i;
      robots_[i++] = number;
    }
    const ir::Play& play = playbook_->plays[static_cast<std::size_t>(selection.play)];
    const std::vector<std::int32_t>& roles = play.roles_for_count[n - 1];
    for (std::size_t s = 0; s < n; ++s) {
      const auto m = static_cast<std::size_t>(roles[s]);
      for (std::size_t r = 0; r < n; ++r) {
        double utility = kUnknownUtility;
        if (robots_[r] == self_) {
          utility = utility_of(m);
        } else {
          const TeammateView* view = views_[static_cast<std::size_t>(robots_[r])];
          if (view != nullptr && m < view->utilities.size()) utility = view->utilities[m];
        }
        matrix_[s * n + r] = utility;
      }
    }
    allocate(roles, std::span<const std::int32_t>(previous_.data(), n),
             std::span<const double>(matrix_.data(), n * n),
             std::span<std::int32_t>(assigned_.data(), n));
    role = assigned_[self_index];
  }

  const bool play_changes = selection.play != play_;
  const Reason role_reason = play_changes             ? selection.reason
                             : agents != last_agents_ ? Reason::TeamChanged
                                                      : Reason::Reassigned;
  set_play(selection.play, selection.reason);
  set_role(role, role_reason);
  last_agents_ = agents;
}

}  // namespace huddle::sim::coord
