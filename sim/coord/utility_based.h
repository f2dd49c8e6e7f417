// Spaan, Vlassis & Groen's role assignment with a team strategy (§3.1, §4.1), for one robot.
//
// Every robot runs the play selector itself (Fig. 3 with FORBID: the team strategy), computes its
// own utility F_m for every role of the playbook (so that a teammate that has settled on another
// strategy still finds a number for each of its roles), reports them, and assigns roles itself:
// the agents are this robot and the teammates on the field it has heard from within COMM_TIMEOUT,
// FIXED robots left out, k their count; M' is roles_for_count[k-1] of its selected play; each
// role in priority order goes to the remaining agent of highest utility (its own live value, a
// teammate's as last reported; a missing report ranks last), ties to the lower number. Its role is
// whatever it got. With fewer agents the least important roles of M' go unfilled. There is no
// leader and no broadcast: what keeps the team consistent is that everyone runs the same
// computation on the same reported numbers (and what breaks it is that their beliefs differ, as
// the paper's Fig. 1 shows at t = 131).
#pragma once

#include <array>
#include <cstdint>

#include "sim/coord/coordinator.h"

namespace huddle::sim::coord {

class UtilityBasedCoordinator final : public Coordinator {
 public:
  UtilityBasedCoordinator(std::shared_ptr<const ir::Playbook> playbook, int self,
                          const CoordinatorOptions& options);

 private:
  void run(const CoordinationInput& input, ir::PredicateEvaluator& evaluator) override;

  RobotSet last_agents_;  // the agents of the previous step, to tell a team change apart
  std::vector<std::uint8_t> computed_;  // this step: utilities_[m] is computed

  // Allocation scratch, sized for the largest team.
  std::array<std::int32_t, kMaxRobots> robots_{};
  std::array<std::int32_t, kMaxRobots> previous_{};  // all -1: Spaan's F keeps no role
  std::array<std::int32_t, kMaxRobots> assigned_{};
  std::array<double, kMaxRobots * kMaxRobots> matrix_{};
};

}  // namespace huddle::sim::coord
