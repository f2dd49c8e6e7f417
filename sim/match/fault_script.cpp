#include "sim/match/fault_script.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace huddle::sim::match {

FaultSchedule::FaultSchedule(FaultScript script, double step_seconds)
    : script_(std::move(script)), step_seconds_(step_seconds) {
  std::stable_sort(script_.robot_faults.begin(), script_.robot_faults.end(),
                   [](const RobotFault& a, const RobotFault& b) { return a.at < b.at; });
  std::stable_sort(script_.leader_crashes.begin(), script_.leader_crashes.end(),
                   [](const LeaderCrash& a, const LeaderCrash& b) { return a.at < b.at; });
  outage_started_.assign(script_.network_outages.size(), false);
  outage_ended_.assign(script_.network_outages.size(), false);
}

std::int64_t FaultSchedule::step_at(double t) const {
  return referee::first_step_reaching(t, step_seconds_);
}

const FaultSchedule::Due& FaultSchedule::advance(std::int64_t step) {
  due_.removals.clear();
  due_.leader_crashes.clear();
  due_.outages.clear();
  const auto& faults = script_.robot_faults;
  while (next_robot_fault_ < faults.size() && step_at(faults[next_robot_fault_].at) <= step) {
    const RobotFault& f = faults[next_robot_fault_++];
    due_.removals.push_back({f.robot, f.duration, f.for_good});
  }
  const auto& crashes = script_.leader_crashes;
  while (next_leader_crash_ < crashes.size() && step_at(crashes[next_leader_crash_].at) <= step) {
    due_.leader_crashes.push_back(crashes[next_leader_crash_++].team);
  }
  for (std::size_t i = 0; i < script_.network_outages.size(); ++i) {
    const net::Outage& o = script_.network_outages[i];
    if (!outage_started_[i] && step_at(o.start) <= step) {
      outage_started_[i] = true;
      due_.outages.push_back({o.team, true});
    }
    if (outage_started_[i] && !outage_ended_[i] && step_at(o.end) <= step) {
      outage_ended_[i] = true;
      due_.outages.push_back({o.team, false});
    }
  }
  return due_;
}

}  // namespace huddle::sim::match
