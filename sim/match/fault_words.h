// The fault words: scripted and random faults as people write them, `crash away:3@120`, the
// same words for `huddle run`'s and `huddle serve`'s fault flags (`--crash away:3@120`), the
// lines of their fault files, and an experiment file's `faults` (docs/experiments.md). Each
// word adds to MatchOptions' fault script or sets one of its fault rates:
//   penalise TEAM:NUMBER@SECONDS[+SECONDS]   a penalty (by default as long as the referee's)
//   crash TEAM:NUMBER@SECONDS                a robot off for good
//   crash-leader TEAM@SECONDS                the team's leader at that moment crashes
//   radio-out TEAM@FROM-TO                   the team's whole radio out
//   penalty-rate R, crash-rate R             random ones, per robot per minute of play
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "sim/match/match_config.h"

namespace huddle::sim::match {

// Every fault word, in the order the messages list them.
inline constexpr std::array<std::string_view, 6> kFaultWords = {
    "penalise", "crash", "crash-leader", "radio-out", "penalty-rate", "crash-rate"};

bool is_fault_word(std::string_view word);

// Adds one fault, a word and its value (`crash`, `away:3@120`), to `options`. On a bad value,
// what the word needs ("TEAM:NUMBER@SECONDS, ... (e.g. away:3@120)") and nothing is added. A
// robot NUMBER is checked against the largest team a match fields, not against the playbooks'
// TEAM, which match_config_problems knows.
std::optional<std::string> add_fault(std::string_view word, std::string_view value,
                                     MatchOptions& options);

// Adds the fault of one line, its word and its value apart by blanks (`crash away:3@120`; no
// comment, the line's ends trimmed or not). On a bad line, what is wrong, without where: "unknown
// fault `X` (the faults: ...)", "`crash` needs one value" or "`crash` needs FORM, not `VALUE`",
// and nothing is added.
std::optional<std::string> add_fault_line(std::string_view line, MatchOptions& options);

}  // namespace huddle::sim::match
