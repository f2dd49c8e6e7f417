// The names of every enumeration the match records carry, one table each (in the style of
// ir/names.h): the log and the protocol write them, the log's reader reads them back,
// and docs/log.md lists them. No other table of these names exists.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "ir/names.h"
#include "sim/match/records.h"

namespace huddle::sim::match {

using ir::Named;

// Every value of `Enum` with its name, in the enumeration's order. Defined for EventKind
// ("play_change", …, "half_time", …), referee::GamePhase ("kickoff", "playing", "goal_scored",
// "half_time", "timeout", "full_time"), referee::RestartKind ("kickoff", "throw_in",
// "goal_kick", "corner_kick", "dropped_ball"), referee::RemovalReason ("illegal_defender",
// "random_penalty", "scripted", "random_crash", "requested"), coord::Reason ("selected",
// "no-longer-applicable", …), behavior::ActionType ("turn", "move", "dribble", "shoot", "seek",
// "chase", "stand"), CoachAction ("timeout", "resume", "force_play", "set_weights",
// "replace_playbook"), CrashRule ("believed_leader", "lowest_active"), CoachRefusal
// ("not_allowed", "unknown_play", "bad_value", "bad_playbook": the protocol's error codes too)
// and referee::TrialEndingKind ("goal", "back_line", "post", "time_limit").
template <class Enum>
std::span<const Named<Enum>> all_names();
template <>
std::span<const Named<EventKind>> all_names();
template <>
std::span<const Named<referee::GamePhase>> all_names();
template <>
std::span<const Named<referee::RestartKind>> all_names();
template <>
std::span<const Named<referee::RemovalReason>> all_names();
template <>
std::span<const Named<coord::Reason>> all_names();
template <>
std::span<const Named<behavior::ActionType>> all_names();
template <>
std::span<const Named<CoachAction>> all_names();
template <>
std::span<const Named<CrashRule>> all_names();
template <>
std::span<const Named<CoachRefusal>> all_names();
template <>
std::span<const Named<referee::TrialEndingKind>> all_names();

// The name of `value`; "?" for a value outside its enumeration.
template <class Enum>
std::string_view name(Enum value) {
  const auto names = all_names<Enum>();
  const auto i = static_cast<std::size_t>(value);
  return i < names.size() ? names[i].name : std::string_view("?");
}

// The value of that name, or nullopt.
template <class Enum>
std::optional<Enum> find_name(std::string_view text) {
  for (const Named<Enum>& n : all_names<Enum>()) {
    if (n.name == text) return n.value;
  }
  return std::nullopt;
}

}  // namespace huddle::sim::match
