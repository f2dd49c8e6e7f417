#include "ir/names.h"

#include <array>
#include <cstddef>

namespace huddle::ir {
namespace {

constexpr std::array<Named<Behavior>, 9> kBehaviors = {{
    {Behavior::KeepGoal, "keep_goal"},
    {Behavior::Defend, "defend"},
    {Behavior::Guard, "guard"},
    {Behavior::Support, "support"},
    {Behavior::Roam, "roam"},
    {Behavior::Attack, "attack"},
    {Behavior::Intercept, "intercept"},
    {Behavior::Dribble, "dribble"},
    {Behavior::Advance, "advance"},
}};
static_assert(in_order(kBehaviors) && kBehaviors.back().value == Behavior::Advance);

// Parallel to kBehaviors; the words of docs/language.md's table of behaviours.
constexpr std::array<std::string_view, kBehaviors.size()> kBehaviorMeanings = {
    "stays on our goal line between the ball and the goal; clears the ball in its region",
    "stands between the ball and our goal; chases the ball when it is in the region",
    "waits in front of our goal; engages only a ball deep in its region",
    "stays behind and beside the ball, ready for a loose ball; chases in the region",
    "covers the part of its region where the ball is likeliest to come; chases in the region",
    "pushes forward; chases, dribbles and shoots when the ball is in the region",
    "goes for the ball wherever it is in the region to gain control of it",
    "with the ball: dribbles towards their goal, then shoots",
    "moves up towards their goal alongside the attack, without chasing",
};

constexpr std::array<Named<Scheme>, 3> kSchemes = {{
    {Scheme::PlayBased, "plays"},
    {Scheme::UtilityBased, "utility"},
    {Scheme::Greedy, "greedy"},
}};
static_assert(in_order(kSchemes) && kSchemes.back().value == Scheme::Greedy);

constexpr std::array<Named<Selection>, 2> kSelections = {{
    {Selection::Best, "best"},
    {Selection::Weighted, "weighted"},
}};
static_assert(in_order(kSelections) && kSelections.back().value == Selection::Weighted);

constexpr std::array<Named<UpdateRule>, 3> kUpdateRules = {{
    {UpdateRule::Hedge, "hedge"},
    {UpdateRule::Exp3, "exp3"},
    {UpdateRule::Gradient, "gradient"},
}};
static_assert(in_order(kUpdateRules) && kUpdateRules.back().value == UpdateRule::Gradient);

constexpr std::array<OutcomeInfo, 7> kOutcomes = {{
    {OutcomeKind::GoalFor, "goal_for", "goalFor", "we scored"},
    {OutcomeKind::GoalAgainst, "goal_against", "goalAgainst", "they scored"},
    {OutcomeKind::TheirHalf, "their_half", "theirHalf",
     "the ball crossed the centre line into their half"},
    {OutcomeKind::PossessionWon, "possession_won", "possessionWon",
     "the team's possession belief became ours"},
    {OutcomeKind::PossessionLost, "possession_lost", "possessionLost",
     "the team's possession belief became theirs, from ours"},
    {OutcomeKind::Timeout, "timeout", "timeout", "the play ran its DURATION"},
    {OutcomeKind::Predicate, "predicate", "", "a predicate became true"},
}};
constexpr bool outcomes_in_order() {
  for (std::size_t i = 0; i < kOutcomes.size(); ++i) {
    if (static_cast<std::size_t>(kOutcomes[i].kind) != i) return false;
  }
  return kOutcomes.back().kind == OutcomeKind::Predicate;
}
static_assert(outcomes_in_order());

constexpr std::array<Named<ValueType>, 4> kValueTypes = {{
    {ValueType::Number, "number"},
    {ValueType::Boolean, "boolean"},
    {ValueType::Possession, "possession"},
    {ValueType::Point, "point"},
}};
static_assert(in_order(kValueTypes) && kValueTypes.back().value == ValueType::Point);

constexpr std::array<Named<RoleForm>, 2> kRoleForms = {{
    {RoleForm::Roles, "roles"},
    {RoleForm::Order, "order"},
}};
static_assert(in_order(kRoleForms) && kRoleForms.back().value == RoleForm::Order);

constexpr std::array<OpInfo, 24> kOps = {{
    {Op::Constant, "constant", 0, false},
    {Op::Feature, "feature", 0, false},
    {Op::Predicate, "predicate", 0, false},
    {Op::Not, "not", 1, false},
    {Op::Neg, "neg", 1, false},
    {Op::And, "and", 2, false},
    {Op::Or, "or", 2, false},
    {Op::Add, "add", 2, false},
    {Op::Sub, "sub", 2, false},
    {Op::Mul, "mul", 2, false},
    {Op::Div, "div", 2, false},
    {Op::Lt, "lt", 2, true},
    {Op::Le, "le", 2, true},
    {Op::Gt, "gt", 2, true},
    {Op::Ge, "ge", 2, true},
    {Op::Eq, "eq", 2, false},
    {Op::Ne, "ne", 2, false},
    {Op::Abs, "abs", 1, false},
    {Op::Min, "min", 2, false},
    {Op::Max, "max", 2, false},
    {Op::Clamp, "clamp", 3, false},
    {Op::If, "if", 3, false},
    {Op::MakePoint, "point", 2, false},
    {Op::Distance, "distance", 2, false},
}};
constexpr bool ops_in_order() {
  for (std::size_t i = 0; i < kOps.size(); ++i) {
    if (static_cast<std::size_t>(kOps[i].op) != i) return false;
  }
  return kOps.back().op == Op::Distance;
}
static_assert(ops_in_order());

template <typename Enum, std::size_t N>
std::optional<Enum> find_in(const std::array<Named<Enum>, N>& table, std::string_view name) {
  for (const Named<Enum>& entry : table) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
bool valid_in(const std::array<Named<Enum>, N>& /*table*/, Enum value) {
  return static_cast<std::size_t>(value) < N;
}

template <typename Enum, std::size_t N>
std::string_view name_in(const std::array<Named<Enum>, N>& table, Enum value) {
  return valid_in(table, value) ? table[static_cast<std::size_t>(value)].name : "?";
}

}  // namespace

std::span<const Named<Behavior>> all_behaviors() { return kBehaviors; }
std::optional<Behavior> find_behavior(std::string_view name) { return find_in(kBehaviors, name); }
std::string_view name(Behavior behavior) { return name_in(kBehaviors, behavior); }
bool is_valid(Behavior behavior) { return valid_in(kBehaviors, behavior); }
std::string_view describe(Behavior behavior) {
  return is_valid(behavior) ? kBehaviorMeanings[static_cast<std::size_t>(behavior)] : "?";
}

std::span<const Named<Scheme>> all_schemes() { return kSchemes; }
std::optional<Scheme> find_scheme(std::string_view name) { return find_in(kSchemes, name); }
std::string_view name(Scheme scheme) { return name_in(kSchemes, scheme); }
bool is_valid(Scheme scheme) { return valid_in(kSchemes, scheme); }

std::span<const Named<Selection>> all_selections() { return kSelections; }
std::optional<Selection> find_selection(std::string_view name) {
  return find_in(kSelections, name);
}
std::string_view name(Selection selection) { return name_in(kSelections, selection); }
bool is_valid(Selection selection) { return valid_in(kSelections, selection); }

std::span<const Named<UpdateRule>> all_update_rules() { return kUpdateRules; }
std::optional<UpdateRule> find_update_rule(std::string_view name) {
  return find_in(kUpdateRules, name);
}
std::string_view name(UpdateRule rule) { return name_in(kUpdateRules, rule); }
bool is_valid(UpdateRule rule) { return valid_in(kUpdateRules, rule); }

std::span<const OutcomeInfo> all_outcomes() { return kOutcomes; }
std::optional<OutcomeKind> find_outcome_kind(std::string_view name) {
  for (const OutcomeInfo& outcome : kOutcomes) {
    if (outcome.name == name) return outcome.kind;
  }
  return std::nullopt;
}
const OutcomeInfo* find_outcome_word(std::string_view word) {
  if (word.empty()) return nullptr;
  for (const OutcomeInfo& outcome : kOutcomes) {
    if (outcome.word == word) return &outcome;
  }
  return nullptr;
}
std::string_view name(OutcomeKind kind) {
  return is_valid(kind) ? kOutcomes[static_cast<std::size_t>(kind)].name : "?";
}
bool is_valid(OutcomeKind kind) { return static_cast<std::size_t>(kind) < kOutcomes.size(); }

std::span<const Named<ValueType>> all_value_types() { return kValueTypes; }
std::optional<ValueType> find_value_type(std::string_view name) {
  return find_in(kValueTypes, name);
}
std::string_view name(ValueType type) { return name_in(kValueTypes, type); }
bool is_valid(ValueType type) { return valid_in(kValueTypes, type); }

std::span<const Named<RoleForm>> all_role_forms() { return kRoleForms; }
std::optional<RoleForm> find_role_form(std::string_view name) { return find_in(kRoleForms, name); }
std::string_view name(RoleForm form) { return name_in(kRoleForms, form); }
bool is_valid(RoleForm form) { return valid_in(kRoleForms, form); }

std::span<const OpInfo> all_ops() { return kOps; }
const OpInfo& info(Op op) { return kOps[static_cast<std::size_t>(op)]; }
const OpInfo* find_op(std::string_view name) {
  for (const OpInfo& op : kOps) {
    if (op.name == name) return &op;
  }
  return nullptr;
}
std::string_view name(Op op) { return is_valid(op) ? info(op).name : "?"; }
bool is_valid(Op op) { return static_cast<std::size_t>(op) < kOps.size(); }

}  // namespace huddle::ir
