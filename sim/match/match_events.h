// Event translation: what the coordination layer and the referee report during a match, as the
// match's event records (records.h; docs/log.md lists each
// kind and its fields). The match collects one tick's events in an EventList and writes them in
// order.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "ir/ir.h"
#include "sim/coord/events.h"
#include "sim/match/records.h"
#include "sim/physics/profile.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

// One tick's events. The storage is kept from tick to tick, so that a tick seldom allocates.
class EventList {
 public:
  // A new event of that kind at the end, its fields at their defaults.
  template <class Event>
  Event& add(double time) {
    if (count_ == events_.size()) events_.emplace_back();
    EventRecord& e = events_[count_++];
    e.time = time;
    return e.body.emplace<Event>();
  }
  void push_back(EventRecord event);
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }
  std::span<const EventRecord> events() const { return {events_.data(), count_}; }
  std::span<const EventRecord> events_from(std::size_t first) const {
    return events().subspan(first);
  }

 private:
  std::vector<EventRecord> events_;  // the first count_ are this tick's
  std::size_t count_ = 0;
};

// A name of the playbook's plays or roles, "" for an index outside it (none, or an index of a
// playbook just replaced).
template <class Items>
std::string_view name_at(const Items& items, std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= items.size()) return {};
  return items[static_cast<std::size_t>(index)].name;
}

// A robot number, or none (< 1).
inline std::optional<int> robot_or_none(int number) {
  if (number < 1) return std::nullopt;
  return number;
}

// A robot's play, role or leader change, fallback, held FORBID or outcome, its indices named by
// the robot's playbook; `weights`, the robot's weights after the step (AgentOutput::weights),
// for an outcome's record.
void add_coordination_event(EventList& events, physics::RobotId robot,
                            const coord::CoordinationEvent& event, const ir::Playbook& playbook,
                            std::span<const double> weights, double time);

// What the referee reports, `score` the score after it.
void add_referee_event(EventList& events, const referee::RefereeEvent& event,
                       const std::array<int, 2>& score);

}  // namespace huddle::sim::match
