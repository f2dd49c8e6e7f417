// The semantic phase's results, kept beside the ASTs of the prelude and the playbook (never
// inside them): what every name resolves to, the type of every expression node, the settings
// with their defaults applied, and the order in which predicates can be evaluated. Lowering
// (compiler/lower/) reads only this and the ASTs it points into; the ASTs must outlive it.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "compiler/syntax/ast.h"
#include "ir/features.h"
#include "ir/ir.h"

namespace huddle::sema {

// An expression's type. `Error` marks a node whose error has been reported already: every
// check that meets it stays silent, so that one mistake gives one diagnostic.
enum class Type : std::uint8_t { Number, Boolean, Possession, Point, Error };

// "a number", "a boolean", "a possession", "a point" (the wording of PB401, PB404, PB405).
std::string_view describe(Type type);
// The IR's value type; `type` must not be Error.
ir::ValueType value_type(Type type);

// What one expression node means.
struct ExprInfo {
  Type type = Type::Error;
  ir::Op op = ir::Op::Constant;             // what the node lowers to (when type != Error)
  double constant = 0;                      // Constant: number, boolean 0/1, PossessionValue
  ir::Feature feature = ir::Feature::Half;  // Feature
  std::int32_t predicate = -1;              // Predicate: index into Scope::predicates
  // Comparisons (Lt…Ne): the first continuous feature one of the operands depends on. Other
  // nodes: the first continuous feature their value depends on, not counting what reaches them
  // through a comparison or a logical operator. nullptr when none.
  const ir::FeatureInfo* continuous = nullptr;
  bool folded = false;      // the node is a number computed from literals only…
  double folded_value = 0;  // …with this value (division by zero gives 0, as in the IR)
};

// Every declaration in effect: the prelude's, each replaced in place by the playbook's
// declaration of the same name, then the playbook's own in source order. A name declared twice
// in one file keeps its first declaration here (the second is reported).
struct Scope {
  std::vector<const ast::Predicate*> predicates;
  std::vector<const ast::Role*> roles;
  std::vector<const ast::Play*> plays;  // the playbook's only: the prelude declares none

  std::unordered_map<std::string_view, std::int32_t> predicate_index;
  std::unordered_map<std::string_view, std::int32_t> role_index;
  std::unordered_map<std::string_view, std::int32_t> play_index;

  // -1 when there is no such declaration.
  std::int32_t find_predicate(std::string_view name) const;
  std::int32_t find_role(std::string_view name) const;
  std::int32_t find_play(std::string_view name) const;
};

struct PredicateInfo {
  std::vector<std::int32_t> depends_on;  // predicates its expression reads, in order of use
  double hysteresis = 0;                 // HYSTERESIS band, 0 when none (or invalid)
  double hold = 0;                       // s, HOLD, 0 when none
  bool has_hysteresis = false;           // HYSTERESIS written, valid or not
  bool has_hold = false;                 // HOLD written, valid or not
  bool in_cycle = false;                 // part of a dependency cycle (reported as PB212)
};

struct RoleInfo {
  ir::Behavior behavior = ir::Behavior::Roam;
  ir::Region region;                   // REGION, or the whole field
  const ast::Expr* utility = nullptr;  // UTILITY; nullptr means the default `-timeToBall`
};

struct PlayInfo {
  double weight = 1;  // WEIGHT, or the default 1
  // ROLES k for k = 1..ir::kMaxTeamSize (the largest TEAM, hence the most ROLES a play needs):
  // the first directive of each count, nullptr when absent.
  std::array<const ast::RolesDirective*, ir::kMaxTeamSize + 1> roles_by_count{};
  const ast::OrderDirective* order = nullptr;  // the first ORDER, nullptr when absent
  double duration = 0;                         // s, DURATION; 0 when absent (or invalid)
};

// The playbook-level settings with their defaults applied.
struct Settings {
  int team_size = 4;             // TEAM
  bool team_size_known = true;   // false after an invalid TEAM: checks that need it stay silent
  int assignable = 4;            // TEAM minus the FIXED robots: what ROLES and ORDER serve
  bool assignable_known = true;  // false when team_size is unknown or every robot is FIXED
  double comm_timeout = 1.0;     // s
  int fixed_leader = 0;          // LEADER n: robot n; 0 for `LEADER lowest`, the election
  ir::Scheme scheme = ir::Scheme::PlayBased;
  double greedy_hysteresis = 0;     // s
  std::int32_t default_play = -1;   // index into Scope::plays; -1 when there is none
  bool default_implicit = false;    // no DEFAULT: the first play is the default
  std::vector<ir::Fixed> fixed;     // the valid FIXED lines, role = index into Scope::roles
  std::vector<ir::Forbid> forbids;  // the valid FORBID lines, as written (duplicates kept)
  ir::Selection selection = ir::Selection::Best;  // SELECTION
  // ADAPT (enabled when given) and the valid OUTCOME lines, in source order. A Predicate
  // outcome's index is into Scope::predicates here; lowering renumbers it to the IR's order.
  ir::Adaptation adaptation;
  const ast::AdaptSetting* adapt = nullptr;   // the first ADAPT, nullptr when absent
  const ast::BoundsOption* bounds = nullptr;  // its first BOUNDS when valid, else nullptr
  bool bounds_known = true;  // false after an invalid BOUNDS: the weights' check stays silent
};

// What a name can stand for, for the tools that follow names (the language server).
enum class SymbolKind : std::uint8_t { Predicate, Role, Play, Feature, Behavior };

// One use of a declared or built-in name: a predicate in an expression or an APPLICABLE line, a
// role in ROLES, ORDER or FIXED, a play in DEFAULT or FORBID, a feature in an expression, a
// behaviour in BEHAVIOR. Declarations themselves are not references (their names are in Scope).
struct Reference {
  SymbolKind kind = SymbolKind::Predicate;
  // Predicate, Role, Play: the index into Scope's list; Feature, Behavior: the enumerator.
  std::int32_t index = -1;
  diag::SourceRange range;  // the name as written (`ball.x` whole for a member feature)
};

struct SemanticModel {
  const ast::Playbook* prelude = nullptr;
  const ast::Playbook* playbook = nullptr;
  Scope scope;
  std::vector<PredicateInfo> predicates;  // parallel to scope.predicates
  std::vector<RoleInfo> roles;            // parallel to scope.roles
  std::vector<PlayInfo> plays;            // parallel to scope.plays
  Settings settings;
  // Every predicate exactly once, each after the predicates it reads (cycle members in some
  // order of their own): the order of the IR's predicate list.
  std::vector<std::int32_t> predicate_order;
  // The meaning of every expression node that was checked, keyed by the node.
  std::unordered_map<const ast::Expr*, ExprInfo> exprs;
  // Every name that resolved, in both files, ordered by position (file, line, column).
  std::vector<Reference> references;

  // The node must have been checked (every node of a declaration in scope is).
  const ExprInfo& info(const ast::Expr& expr) const { return exprs.at(&expr); }
};

}  // namespace huddle::sema
