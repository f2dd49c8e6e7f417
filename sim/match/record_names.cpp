#include "sim/match/record_names.h"

#include <array>
#include <cstddef>

namespace huddle::sim::match {
namespace {

using ir::in_order;

constexpr std::array<Named<EventKind>, 27> kEventKinds = {{
    {EventKind::PlayChange, "play_change"},
    {EventKind::RoleChange, "role_change"},
    {EventKind::LeaderChange, "leader_change"},
    {EventKind::FallbackEntered, "fallback_entered"},
    {EventKind::FallbackLeft, "fallback_left"},
    {EventKind::ForbidHeld, "forbid_held"},
    {EventKind::Outcome, "outcome"},
    {EventKind::TeamLeaderChange, "team_leader_change"},
    {EventKind::LeadersSplit, "leaders_split"},
    {EventKind::LeadersMerged, "leaders_merged"},
    {EventKind::LeaderCrash, "leader_crash"},
    {EventKind::Coach, "coach"},
    {EventKind::Goal, "goal"},
    {EventKind::OutOfPlay, "out_of_play"},
    {EventKind::Restart, "restart"},
    {EventKind::BallDropped, "ball_dropped"},
    {EventKind::Penalty, "penalty"},
    {EventKind::Return, "return"},
    {EventKind::Crash, "crash"},
    {EventKind::Timeout, "timeout"},
    {EventKind::Resume, "resume"},
    {EventKind::HalfTime, "half_time"},
    {EventKind::SecondHalf, "second_half"},
    {EventKind::FullTime, "full_time"},
    {EventKind::NetworkOutageStart, "network_outage_start"},
    {EventKind::NetworkOutageEnd, "network_outage_end"},
    {EventKind::TrialEnd, "trial_end"},
}};
static_assert(in_order(kEventKinds) && kEventKinds.back().value == EventKind::TrialEnd);
static_assert(kEventKinds.size() == std::variant_size_v<EventBody>);

using referee::GamePhase;
constexpr std::array<Named<GamePhase>, 6> kPhases = {{
    {GamePhase::Kickoff, "kickoff"},
    {GamePhase::Playing, "playing"},
    {GamePhase::GoalScored, "goal_scored"},
    {GamePhase::HalfTime, "half_time"},
    {GamePhase::Timeout, "timeout"},
    {GamePhase::FullTime, "full_time"},
}};
static_assert(in_order(kPhases) && kPhases.back().value == GamePhase::FullTime);

using referee::RestartKind;
constexpr std::array<Named<RestartKind>, 5> kRestarts = {{
    {RestartKind::Kickoff, "kickoff"},
    {RestartKind::ThrowIn, "throw_in"},
    {RestartKind::GoalKick, "goal_kick"},
    {RestartKind::CornerKick, "corner_kick"},
    {RestartKind::DroppedBall, "dropped_ball"},
}};
static_assert(in_order(kRestarts) && kRestarts.back().value == RestartKind::DroppedBall);

using referee::RemovalReason;
constexpr std::array<Named<RemovalReason>, 5> kRemovalReasons = {{
    {RemovalReason::IllegalDefender, "illegal_defender"},
    {RemovalReason::RandomPenalty, "random_penalty"},
    {RemovalReason::Scripted, "scripted"},
    {RemovalReason::RandomCrash, "random_crash"},
    {RemovalReason::Requested, "requested"},
}};
static_assert(in_order(kRemovalReasons) &&
              kRemovalReasons.back().value == RemovalReason::Requested);

using coord::Reason;
constexpr std::array<Named<Reason>, 12> kReasons = {{
    {Reason::Selected, "selected"},
    {Reason::NoLongerApplicable, "no-longer-applicable"},
    {Reason::Forbidden, "forbidden"},
    {Reason::Forced, "forced"},
    {Reason::Fallback, "fallback"},
    {Reason::Recovered, "recovered"},
    {Reason::Broadcast, "broadcast"},
    {Reason::Takeover, "takeover"},
    {Reason::TeamChanged, "team-changed"},
    {Reason::Reassigned, "reassigned"},
    {Reason::Drawn, "drawn"},
    {Reason::Outcome, "outcome"},
}};
static_assert(in_order(kReasons) && kReasons.back().value == Reason::Outcome);

using behavior::ActionType;
constexpr std::array<Named<ActionType>, behavior::kActionTypes> kActions = {{
    {ActionType::Turn, "turn"},
    {ActionType::Move, "move"},
    {ActionType::Dribble, "dribble"},
    {ActionType::Shoot, "shoot"},
    {ActionType::Seek, "seek"},
    {ActionType::Chase, "chase"},
    {ActionType::Stand, "stand"},
}};
static_assert(in_order(kActions) && kActions.back().value == ActionType::Stand);

constexpr std::array<Named<CoachAction>, 7> kCoachActions = {{
    {CoachAction::Timeout, "timeout"},
    {CoachAction::Resume, "resume"},
    {CoachAction::ForcePlay, "force_play"},
    {CoachAction::SetWeights, "set_weights"},
    {CoachAction::ReplacePlaybook, "replace_playbook"},
    {CoachAction::FreezeWeights, "freeze_weights"},
    {CoachAction::ResetWeights, "reset_weights"},
}};
static_assert(in_order(kCoachActions) && kCoachActions.back().value == CoachAction::ResetWeights);

constexpr std::array<Named<CrashRule>, 2> kCrashRules = {{
    {CrashRule::BelievedLeader, "believed_leader"},
    {CrashRule::LowestActive, "lowest_active"},
}};
static_assert(in_order(kCrashRules) && kCrashRules.back().value == CrashRule::LowestActive);

constexpr std::array<Named<CoachRefusal>, 4> kCoachRefusals = {{
    {CoachRefusal::NotAllowed, "not_allowed"},
    {CoachRefusal::UnknownPlay, "unknown_play"},
    {CoachRefusal::BadValue, "bad_value"},
    {CoachRefusal::BadPlaybook, "bad_playbook"},
}};
static_assert(in_order(kCoachRefusals) && kCoachRefusals.back().value == CoachRefusal::BadPlaybook);

using referee::TrialEndingKind;
constexpr std::array<Named<TrialEndingKind>, 4> kTrialEndings = {{
    {TrialEndingKind::Goal, "goal"},
    {TrialEndingKind::BackLine, "back_line"},
    {TrialEndingKind::Post, "post"},
    {TrialEndingKind::TimeLimit, "time_limit"},
}};
static_assert(in_order(kTrialEndings) && kTrialEndings.back().value == TrialEndingKind::TimeLimit);

}  // namespace

template <>
std::span<const Named<EventKind>> all_names() {
  return kEventKinds;
}
template <>
std::span<const Named<GamePhase>> all_names() {
  return kPhases;
}
template <>
std::span<const Named<RestartKind>> all_names() {
  return kRestarts;
}
template <>
std::span<const Named<RemovalReason>> all_names() {
  return kRemovalReasons;
}
template <>
std::span<const Named<Reason>> all_names() {
  return kReasons;
}
template <>
std::span<const Named<ActionType>> all_names() {
  return kActions;
}
template <>
std::span<const Named<CoachAction>> all_names() {
  return kCoachActions;
}
template <>
std::span<const Named<CrashRule>> all_names() {
  return kCrashRules;
}

template <>
std::span<const Named<CoachRefusal>> all_names() {
  return kCoachRefusals;
}

template <>
std::span<const Named<TrialEndingKind>> all_names() {
  return kTrialEndings;
}

}  // namespace huddle::sim::match
