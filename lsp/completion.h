// Completion: what may be written at a position, from the compiler's own tokens before it, and
// the names of the file's analysis that fit. Only roles after `ROLES k`, only plays after
// `FORBID` or `DEFAULT`, only predicates after `APPLICABLE`, the outcome words and predicates
// after `OUTCOME`, the words of `SELECTION` and `ADAPT` after them, expression names in a
// PREDICATE's or UTILITY's expression, members after `ball.`, keywords where a directive or
// declaration may start.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "lsp/position.h"

namespace huddle::lsp {

struct CompletionContext {
  enum class Kind : std::uint8_t {
    Nothing,      // a new name (after PLAY, ROLE, PREDICATE) or a number is expected
    Keywords,     // a declaration, or a directive or clause of `within`
    Roles,        // ROLES k …, ORDER …, FIXED n …
    Plays,        // DEFAULT …, FORBID … -> …
    Predicates,   // APPLICABLE …
    Behaviors,    // BEHAVIOR …
    Schemes,      // COORDINATION …
    Selections,   // SELECTION …
    UpdateRules,  // ADAPT …
    Outcomes,     // OUTCOME …: the built-in outcome words and the predicates
    Expression,   // an operand of an expression: predicates, features, functions, constants
    Member,       // after `object.`: the members of `object`
  };
  // The declaration the position is in, for which directives or clauses come next.
  enum class Within : std::uint8_t { Top, Play, Role, Predicate, Coordination, Adapt };

  Kind kind = Kind::Keywords;
  Within within = Within::Top;
  std::string object;  // Member: the name before the dot
  std::string prefix;  // the part of a word already typed before the position
};

// The context at 1-based `place` (a code-point column) of playbook `text`.
CompletionContext completion_context(std::string_view text, Place place);

struct CompletionItem {
  enum class Kind : std::uint8_t {
    Keyword,
    Predicate,
    Role,
    Play,
    Behavior,
    Scheme,  // a word of COORDINATION, SELECTION or ADAPT
    Feature,
    Function,
    Constant
  };
  std::string label;
  Kind kind = Kind::Keyword;
  std::string detail;  // one line: a predicate's definition, a feature's type…
};

// The candidates for `context` among the names of `analysis` (its playbook's and the prelude's),
// those starting with the context's prefix, in a stable order.
std::vector<CompletionItem> complete(const compiler::Analysis& analysis,
                                     const CompletionContext& context);

}  // namespace huddle::lsp
