// A match as an experiment's trial, and the experiment's scripted coach: what MatchConfig's
// `trial` and `coach_schedule` hold. The trial's rules are the referee's (sim/referee/referee.h:
// its start, its endings); the schedule is the match's, applied at its times whatever the phase
// of play and logged as coach events marked `scheduled` (docs/log.md).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim/referee/referee.h"

namespace huddle::sim::match {

// The trial's set-up and endings (plain data, units in referee.h).
using TrialSetup = referee::TrialSetup;
using TrialEndingKind = referee::TrialEndingKind;
using TrialEnding = referee::TrialEnding;
using StartPose = referee::StartPose;

// A play's new weight in a coach's set_weights.
struct PlayWeight {
  std::string play;
  double weight = 0;
};

// One action of an experiment's schedule, applied at `at` whatever the phase of play (the
// experiment is not a live coach: no halftime or timeout needed), and logged as the coach event
// it is, marked scheduled. Checked as the live coach's calls are otherwise (the play known to
// the team's current playbook, the values), and refused in the log when it fails.
struct ScheduledCoachAction {
  enum class Kind : std::uint8_t { ForcePlay, SetWeights };

  // s, match time: applied between the ticks, before the first tick that starts at or after it
  // (at 0: before the first tick).
  double at = 0;
  int team = 0;
  Kind kind = Kind::ForcePlay;
  std::string play;  // ForcePlay: a play of the team's playbook
  // ForcePlay: s of match time the play is held (as Match::force_play, counted from the
  // robots' next decision when the ball is in play); infinity: until another forced play.
  double hold_seconds = std::numeric_limits<double>::infinity();
  std::vector<PlayWeight> weights;  // SetWeights: the plays named, the others keep theirs
};

}  // namespace huddle::sim::match
