#include "sim/coord/events.h"

namespace huddle::sim::coord {

std::string_view name(EventKind kind) {
  switch (kind) {
    case EventKind::PlayChanged:
      return "play-changed";
    case EventKind::RoleChanged:
      return "role-changed";
    case EventKind::LeaderChanged:
      return "leader-changed";
    case EventKind::FallbackEntered:
      return "fallback-entered";
    case EventKind::FallbackLeft:
      return "fallback-left";
    case EventKind::ForbidHeld:
      return "forbid-held";
  }
  return "?";
}

std::string_view name(Reason reason) {
  switch (reason) {
    case Reason::Selected:
      return "selected";
    case Reason::NoLongerApplicable:
      return "no-longer-applicable";
    case Reason::Forbidden:
      return "forbidden";
    case Reason::Forced:
      return "forced";
    case Reason::Fallback:
      return "fallback";
    case Reason::Recovered:
      return "recovered";
    case Reason::Broadcast:
      return "broadcast";
    case Reason::Takeover:
      return "takeover";
    case Reason::TeamChanged:
      return "team-changed";
    case Reason::Reassigned:
      return "reassigned";
  }
  return "?";
}

}  // namespace huddle::sim::coord
