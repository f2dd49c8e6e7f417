// The baseline McMillen & Veloso improve on (§2: CMPack before 2005, after Vail & Veloso),
// recomputed every tick by each robot on its own: the Attacker is the robot that reaches the ball
// soonest, the Defender the one of the rest closest to our goal, every other robot a Supporter;
// one robot is only an Attacker, two are an Attacker and a Defender. The robots considered are
// this robot and the teammates on the field it has heard from within COMM_TIMEOUT, FIXED robots
// left out (they keep their role), ties to the lower number.
//
// Hysteresis (the paper's "a role switch will not occur unless one robot is significantly more
// suited"): with h > 0 seconds, the robot this robot last computed as Attacker keeps the role
// unless another is faster to the ball by more than h. With h = 0 the fastest robot always
// takes it, so two robots with oscillating times swap the role at every crossing.
//
// The play is the default play, reported for the logs; a forced play has no effect.
#pragma once

#include <cstdint>

#include "sim/coord/coordinator.h"

namespace huddle::sim::coord {

class GreedyCoordinator final : public Coordinator {
 public:
  // Throws std::invalid_argument when the playbook has no role named Attacker, Defender or
  // Supporter (the prelude's).
  GreedyCoordinator(std::shared_ptr<const ir::Playbook> playbook, int self,
                    const CoordinatorOptions& options);

 private:
  void run(const CoordinationInput& input, ir::PredicateEvaluator& evaluator) override;

  std::int32_t attacker_role_ = -1;
  std::int32_t defender_role_ = -1;
  std::int32_t supporter_role_ = -1;
  double hysteresis_ = 0;  // s
  int attacker_ = -1;      // the robot this robot computed as Attacker at the previous step
  RobotSet last_agents_;
};

}  // namespace huddle::sim::coord
