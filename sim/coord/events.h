// What a coordinator reports happened to its agent in one step: the match log's play changes
// with their reason, role changes, leader changes and fallbacks to the default play (docs/log.md).
// Plain values; their names are the match records' (sim/match/record_names.h).
#pragma once

#include <cstdint>

namespace huddle::sim::coord {

enum class EventKind : std::uint8_t {
  PlayChanged,      // from/to: play indices (-1: none yet)
  RoleChanged,      // from/to: this robot's role indices (-1: none)
  LeaderChanged,    // from/to: the robot whose assignment this robot runs (-1: none, in fallback)
  FallbackEntered,  // from: the play left (-1 at the start); to: the default play
  FallbackLeft,     // from: the default play; to: the play now run
  // FORBID kept the team from switching: from = the current play (kept or left for a lighter
  // one), to = the play Fig. 3 alone would have chosen. Reported once when the block starts,
  // not every tick it lasts.
  ForbidHeld,
  // The leader saw one of the playbook's OUTCOME lines happen to the play it runs, which ends
  // it (ADAPT: and updated the play's weight, unless the coach froze them): from = the play,
  // to = the outcome's index in ir::Adaptation::outcomes.
  OutcomeSeen,
};

enum class Reason : std::uint8_t {
  Selected,            // the selector chose a heavier applicable play (or the first play)
  NoLongerApplicable,  // the current play's conditions stopped holding; a lighter play won
  Forbidden,           // FORBID a -> b kept a (ForbidHeld)
  Forced,              // the coach forced the play (Coordinator::force_play)
  Fallback,            // no play broadcast within COMM_TIMEOUT: the default play by the rule
  Recovered,           // a broadcast heard again after a fallback
  Broadcast,           // adopted from the leader's broadcast
  Takeover,            // this robot became the leader and now decides
  TeamChanged,         // the set of active assignable robots changed (penalty, return, crash)
  Reassigned,          // the utility or greedy scheme's per-tick recomputation moved the role
  Drawn,               // SELECTION weighted drew the play when the last one ended
  Outcome,             // an OUTCOME line happened (OutcomeSeen)
};

struct CoordinationEvent {
  EventKind kind = EventKind::PlayChanged;
  Reason reason = Reason::Selected;
  std::int32_t from = -1;
  std::int32_t to = -1;
  friend bool operator==(const CoordinationEvent&, const CoordinationEvent&) = default;
};

}  // namespace huddle::sim::coord
