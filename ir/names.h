// The names of the IR's enumerations other than features (ir/features.h): one table per
// enumeration, shared by the semantic phase (BEHAVIOR, COORDINATION, SELECTION, ADAPT and
// OUTCOME words), the JSON writer
// and loader, and docs/ir.md. No JSON here.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "ir/ir.h"

namespace huddle::ir {

template <typename Enum>
struct Named {
  Enum value;
  std::string_view name;
};

// A table of Named lists its enumeration in order, so that name(value) is an index: true when
// it does (checked at compile time by each table's static_assert).
template <typename Table>
constexpr bool in_order(const Table& table) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (static_cast<std::size_t>(table[i].value) != i) return false;
  }
  return true;
}

// Behaviors by their playbook-language spelling: keep_goal, defend, guard, support, roam, attack,
// intercept, dribble, advance.
std::span<const Named<Behavior>> all_behaviors();
std::optional<Behavior> find_behavior(std::string_view name);
std::string_view name(Behavior behavior);
// What a robot in a role with this behaviour does, in one line (docs/language.md, Roles).
std::string_view describe(Behavior behavior);

// Coordination schemes as `COORDINATION plays|utility|greedy` spells them.
std::span<const Named<Scheme>> all_schemes();
std::optional<Scheme> find_scheme(std::string_view name);
std::string_view name(Scheme scheme);

// Selection modes as `SELECTION best|weighted` spells them (and the JSON).
std::span<const Named<Selection>> all_selections();
std::optional<Selection> find_selection(std::string_view name);
std::string_view name(Selection selection);

// Update rules as `ADAPT hedge|exp3|gradient` spells them (and the JSON).
std::span<const Named<UpdateRule>> all_update_rules();
std::optional<UpdateRule> find_update_rule(std::string_view name);
std::string_view name(UpdateRule rule);

// An outcome kind's two spellings: the JSON's (`goal_for`, as every IR enumeration) and the
// word an OUTCOME line uses (`goalFor`, camelCase like a predicate; empty for Predicate, which
// an OUTCOME line names by the predicate's own name).
struct OutcomeInfo {
  OutcomeKind kind;
  std::string_view name;  // JSON
  std::string_view word;  // playbook language; "" for Predicate
  std::string_view meaning;
};
// Every kind, in the order of the enumeration.
std::span<const OutcomeInfo> all_outcomes();
std::optional<OutcomeKind> find_outcome_kind(std::string_view name);  // by JSON name
const OutcomeInfo* find_outcome_word(std::string_view word);          // by language word
std::string_view name(OutcomeKind kind);

// "number", "boolean", "possession", "point".
std::span<const Named<ValueType>> all_value_types();
std::optional<ValueType> find_value_type(std::string_view name);
std::string_view name(ValueType type);

// "roles", "order".
std::span<const Named<RoleForm>> all_role_forms();
std::optional<RoleForm> find_role_form(std::string_view name);
std::string_view name(RoleForm form);

struct OpInfo {
  Op op;
  std::string_view name;  // lower case: "constant", "lt", "add", "if", "point", "distance"…
  int arity;              // operands read: 0 (none), 1 (a), 2 (a, b) or 3 (a, b, c)
  bool comparison;        // Lt, Le, Gt, Ge: may carry a hysteresis band
};

// Every op, in the order of the Op enumeration.
std::span<const OpInfo> all_ops();
const OpInfo& info(Op op);  // `op` must be one of the enumerators
const OpInfo* find_op(std::string_view name);
std::string_view name(Op op);

// False for a value outside its enumeration (only possible by casting an integer).
bool is_valid(Behavior behavior);
bool is_valid(Scheme scheme);
bool is_valid(Selection selection);
bool is_valid(UpdateRule rule);
bool is_valid(OutcomeKind kind);
bool is_valid(ValueType type);
bool is_valid(RoleForm form);
bool is_valid(Op op);

// Every `name(…)` above returns "?" for a value outside its enumeration.

}  // namespace huddle::ir
