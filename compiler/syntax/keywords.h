// The upper-case keywords of grammar/Playbook.g4 by what they start: a declaration, a PLAY's
// directive, a ROLE's clause, or an option on a declaration's line. The formatter lays lines
// out by them and the language server completes from them; a test checks that together they
// are exactly the grammar's upper-case keywords, each once.
#pragma once

#include <array>
#include <string_view>

namespace huddle::syntax {

inline constexpr std::array<std::string_view, 13> kDeclarationKeywords = {
    "PLAY",  "PREDICATE",    "ROLE",   "TEAM",      "DEFAULT", "COMM_TIMEOUT", "FORBID",
    "FIXED", "COORDINATION", "LEADER", "SELECTION", "ADAPT",   "OUTCOME"};
inline constexpr std::array<std::string_view, 5> kPlayDirectiveKeywords = {
    "APPLICABLE", "ROLES", "ORDER", "WEIGHT", "DURATION"};
inline constexpr std::array<std::string_view, 3> kRoleClauseKeywords = {"BEHAVIOR", "REGION",
                                                                        "UTILITY"};
// HYSTERESIS and HOLD on a PREDICATE (HYSTERESIS also on COORDINATION), RATE and BOUNDS on ADAPT.
inline constexpr std::array<std::string_view, 4> kOptionKeywords = {"HYSTERESIS", "HOLD", "RATE",
                                                                    "BOUNDS"};

}  // namespace huddle::syntax
