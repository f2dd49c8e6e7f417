// Event translation: what the coordination layer, the referee, the leaders' bookkeeping and the
// coach report during a match, as the log's events (docs/log.md lists each kind and its fields).
// The match collects one tick's events in an EventList and writes them in order.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "compiler/ir/ir.h"
#include "sim/coord/events.h"
#include "sim/match/match_log.h"
#include "sim/physics/profile.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

// One tick's events. The storage is kept from tick to tick, so that a tick allocates nothing.
class EventList {
 public:
  // A new event at the end, its fields empty.
  LogEvent& add(double time, std::string_view kind);
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }
  std::span<const LogEvent> events() const { return {events_.data(), count_}; }
  std::span<const LogEvent> events_from(std::size_t first) const { return events().subspan(first); }

 private:
  std::vector<LogEvent> events_;  // the first count_ are this tick's
  std::size_t count_ = 0;
};

// A name of the playbook's plays or roles, "" for an index outside it (none, or an index of a
// playbook just replaced).
template <class Items>
std::string_view name_at(const Items& items, std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= items.size()) return {};
  return items[static_cast<std::size_t>(index)].name;
}

void add_field(LogEvent& event, std::string_view key, LogValue value);
// A robot number, or null for none (< 1).
LogValue robot_or_null(int number);

// A robot's play, role or leader change, fallback or held FORBID, its indices named by the
// robot's playbook.
void add_coordination_event(EventList& events, physics::RobotId robot,
                            const coord::CoordinationEvent& event, const ir::Playbook& playbook,
                            double time);

// What the referee reports, `score` the score after it. A request the match acts on instead of
// logging (RefereeEventKind::LeaderCrashRequested) adds nothing.
void add_referee_event(EventList& events, const referee::RefereeEvent& event,
                       const std::array<int, 2>& score);

// The leader a team's robots follow changed (`team_leader_change`); -1: none.
void add_team_leader_change(EventList& events, double time, int team, int from, int to);
// Two robots or more lead at once (`leaders_split`), or one is left (`leaders_merged`).
void add_leaders_split(EventList& events, double time, int team, std::span<const double> leaders);
void add_leaders_merged(EventList& events, double time, int team, int leader);
// The fault script's leader crash, resolved to `number` by `rule` (-1 and nullptr: no robot).
void add_leader_crash(EventList& events, double time, int team, int number, const char* rule);

// A coach's call: its action and details, and whether it was accepted or refused and why.
LogEvent coach_event(double time, int team, std::string_view action, std::vector<LogField> details,
                     bool accepted, const std::string& reason);

}  // namespace huddle::sim::match
