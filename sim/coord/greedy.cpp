#include "sim/coord/greedy.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace huddle::sim::coord {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::int32_t role_named(const ir::Playbook& playbook, std::string_view name) {
  for (std::size_t r = 0; r < playbook.roles.size(); ++r) {
    if (playbook.roles[r].name == name) return static_cast<std::int32_t>(r);
  }
  throw std::invalid_argument("greedy coordination needs a role named `" + std::string(name) +
                              "` (the prelude's)");
}

// NaN (a robot with no estimate) sorts after every number.
double sane(double value) { return std::isnan(value) ? kInfinity : value; }

}  // namespace

GreedyCoordinator::GreedyCoordinator(std::shared_ptr<const ir::Playbook> playbook, int self,
                                     const CoordinatorOptions& options)
    : Coordinator(std::move(playbook), self, ir::Scheme::Greedy, options),
      attacker_role_(role_named(*playbook_, "Attacker")),
      defender_role_(role_named(*playbook_, "Defender")),
      supporter_role_(role_named(*playbook_, "Supporter")),
      hysteresis_(options.greedy_hysteresis.value_or(playbook_->greedy_hysteresis)) {}

void GreedyCoordinator::run(const CoordinationInput& input, ir::PredicateEvaluator&) {
  RobotSet agents = heard_;
  agents.insert(self_);
  agents = agents & assignable_;

  // Attacker: least time to the ball.
  int attacker = -1;
  double fastest = kInfinity;
  for (int number : agents) {
    const double time = sane(features_of(number)->time_to_ball);
    if (attacker < 0 || time < fastest) {
      attacker = number;
      fastest = time;
    }
  }
  if (hysteresis_ > 0 && attacker_ >= 0 && attacker_ != attacker && agents.contains(attacker_)) {
    const double holder = sane(features_of(attacker_)->time_to_ball);
    if (!(fastest < holder - hysteresis_)) attacker = attacker_;
  }

  // Defender: of the rest, the closest to our goal.
  const ir::Point goal{-input.team.field_length / 2, 0};
  int defender = -1;
  double closest = kInfinity;
  for (int number : agents) {
    if (number == attacker) continue;
    const ir::Point& at = features_of(number)->position;
    const double dx = at.x - goal.x;
    const double dy = at.y - goal.y;
    // sqrt, not hypot: sqrt is correctly rounded, so every build agrees (the determinism rule).
    const double distance = sane(std::sqrt(dx * dx + dy * dy));
    if (defender < 0 || distance < closest) {
      defender = number;
      closest = distance;
    }
  }

  std::int32_t role = -1;
  if (active_.contains(self_) && fixed_.contains(self_)) {
    role = fixed_role(self_);
  } else if (agents.contains(self_)) {
    role = self_ == attacker   ? attacker_role_
           : self_ == defender ? defender_role_
                               : supporter_role_;
  }
  attacker_ = attacker;

  set_play(playbook_->default_play, Reason::Selected);
  set_role(role, agents != last_agents_ ? Reason::TeamChanged : Reason::Reassigned);
  last_agents_ = agents;
}

}  // namespace huddle::sim::coord
