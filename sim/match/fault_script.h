// The fault script of an experiment (MatchConfig::faults): robots taken off the field, "the
// leader crashes", radio outages, at set match times. The match owns it and plays it out step by
// step (FaultSchedule); the referee applies a removal by its rules (referee::ScriptedRemoval) and
// each team's network applies its outages (net::Outage, the one outage type).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/common/robot.h"
#include "sim/net/network.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

// All times are match time, in seconds.
struct RobotFault {
  physics::RobotId robot;
  double at = 0;          // s
  double duration = 0;    // s off the field; ignored when for_good
  bool for_good = false;  // a crash: it never comes back
};

// "The leader of team X crashes at t": the match resolves it to a robot (match.h, step 2).
struct LeaderCrash {
  int team = 0;
  double at = 0;  // s
};

struct FaultScript {
  std::vector<RobotFault> robot_faults;
  std::vector<net::Outage> network_outages;  // each goes to its team's network
  std::vector<LeaderCrash> leader_crashes;
};

// The script by referee step: what falls due at each. A time t falls due at the first step that
// reaches it (step k ends at k x step_seconds; step 1 at the earliest).
class FaultSchedule {
 public:
  FaultSchedule(FaultScript script, double step_seconds);

  struct OutageChange {
    int team = 0;
    bool start = true;  // false: it ended
  };
  struct Due {
    std::vector<referee::ScriptedRemoval> removals;  // in script order of their times
    std::vector<int> leader_crashes;                 // the teams whose leader crashes
    std::vector<OutageChange> outages;
  };

  // What falls due at `step` (1, 2, …; call once per step, in order). Valid until the next call.
  const Due& advance(std::int64_t step);
  const FaultScript& script() const { return script_; }

 private:
  std::int64_t step_at(double t) const;

  FaultScript script_;  // robot faults and leader crashes sorted by time
  double step_seconds_;
  std::size_t next_robot_fault_ = 0;
  std::size_t next_leader_crash_ = 0;
  std::vector<bool> outage_started_;
  std::vector<bool> outage_ended_;
  Due due_;
};

}  // namespace huddle::sim::match
