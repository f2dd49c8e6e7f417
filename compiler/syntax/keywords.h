// The upper-case keywords of grammar/Playbook.g4 by what they start: a declaration, a PLAY's
// directive, a ROLE's clause, or an option on a declaration's line. The formatter lays lines
// out by them and the language server completes from them; a test checks that together they
// are exactly the grammar's upper-case keywords, each once.
#pragma once

#include <array>
#include <string_view>

namespace huddle::syntax {

inline constexpr std::array<std::string_view, 10> kDeclarationKeywords = {
    "PLAY",         "PREDICATE", "ROLE",  "TEAM",         "DEFAULT",
    "COMM_TIMEOUT", "FORBID",    "FIXED", "COORDINATION", "LEADER"};
inline constexpr std::array<std::string_view, 4> kPlayDirectiveKeywords = {"APPLICABLE", "ROLES",
                                                                           "ORDER", "WEIGHT"};
inline constexpr std::array<std::string_view, 3> kRoleClauseKeywords = {"BEHAVIOR", "REGION",
                                                                        "UTILITY"};
inline constexpr std::array<std::string_view, 2> kOptionKeywords = {"HYSTERESIS", "HOLD"};

}  // namespace huddle::syntax
