// The playbook's abstract syntax tree: a plain value tree, built from ANTLR's parse tree by
// compiler/syntax/parse.cpp and never pointing back into it. Every node carries its source
// range. Semantic results (resolved names, types) live beside it in compiler/sema/, not here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "compiler/diag/source.h"

namespace huddle::ast {

using diag::SourceRange;

struct Name {
  std::string text;
  SourceRange range;
};

// A numeric literal as written (`text`) and its value. `signed_literal` directives (WEIGHT,
// REGION) fold a leading minus into `value` and extend `range` over it.
struct Number {
  std::string text;
  double value = 0;
  SourceRange range;
};

// expr, andExpr, notExpr, comparison, additive, multiplicative, unary, primary.
struct Expr {
  enum class Kind {
    Number,  // number
    Bool,    // boolean
    Name,    // name: a feature, a predicate or a constant (`ours`, `ourGoal`…)
    Member,  // name.member: `ball.x`, `self.y`
    Call,    // name(args…): `distance(self, ball)`
    Unary,   // op args[0]: `not`, `-`
    Binary,  // args[0] op args[1]: `and`, `or`, `<`, `<=`, `>`, `>=`, `==`, `!=`, `+`, `-`, `*`,
             // `/`
    Error,   // a part that failed to parse (already reported): sema gives it an error type
             // that suppresses further diagnostics about it
  };
  Kind kind = Kind::Number;
  double number = 0;       // Number
  bool boolean = false;    // Bool
  std::string name;        // Name, Member (the object), Call (the function)
  std::string member;      // Member
  std::string op;          // Unary, Binary: the operator as written
  SourceRange name_range;  // Name, Member, Call: the range of `name` (of `member` for Member)
  std::vector<Expr> args;  // Unary, Binary: operands; Call: arguments
  SourceRange range;       // the whole expression
};

// literal: `p` or `!p` in an APPLICABLE line.
struct Literal {
  bool negated = false;
  Name predicate;
  SourceRange range;
};

// APPLICABLE p q …: one conjunction; a play's lines are a disjunction.
struct Applicable {
  std::vector<Literal> literals;
  SourceRange range;
};

// ROLES k r1 … rk
struct RolesDirective {
  Number count;
  std::vector<Name> roles;
  SourceRange range;
};

// ORDER r1 … rm
struct OrderDirective {
  std::vector<Name> roles;
  SourceRange range;
};

// WEIGHT w
struct WeightDirective {
  Number weight;
  SourceRange range;
};

// DURATION s
struct DurationDirective {
  Number seconds;
  SourceRange range;
};

// PLAY name directives…  Directives are kept as written, duplicates included, so that sema can
// point at the second one.
struct Play {
  Name name;
  std::vector<Applicable> applicable;
  std::vector<RolesDirective> roles;
  std::vector<OrderDirective> orders;
  std::vector<WeightDirective> weights;
  std::vector<DurationDirective> durations;
  SourceRange range;  // the keyword through the last directive
};

// PREDICATE name = expr [HYSTERESIS band] [HOLD seconds]
struct Predicate {
  Name name;
  Expr expr;
  std::vector<Number> hysteresis;  // duplicates kept for diagnostics
  std::vector<Number> hold;
  SourceRange hysteresis_range;  // of the first HYSTERESIS option, when present
  SourceRange hold_range;
  SourceRange range;
};

// REGION x0 y0 x1 y1, field-relative (-1..1 along each axis).
struct Region {
  Number x0, y0, x1, y1;
  SourceRange range;
};

// ROLE name [BEHAVIOR b] [REGION …] [UTILITY expr]
struct Role {
  Name name;
  std::vector<Name> behaviors;
  std::vector<Region> regions;
  std::vector<Expr> utilities;
  std::vector<SourceRange> behavior_ranges;  // of each BEHAVIOR clause, parallel to behaviors
  std::vector<SourceRange> utility_ranges;   // of each UTILITY clause, parallel to utilities
  SourceRange range;
};

// A playbook-level setting with one value; kept as written, duplicates included.
// One line each, with the syntax beside it.
// clang-format off
struct TeamSetting { Number size; SourceRange range; };             // TEAM n
struct DefaultSetting { Name play; SourceRange range; };            // DEFAULT play
struct CommTimeoutSetting { Number seconds; SourceRange range; };   // COMM_TIMEOUT s
struct LeaderSetting {                                              // LEADER rule | LEADER robot
  std::optional<Name> rule;     // a word: `lowest` is the only one (sema checks it)
  std::optional<Number> robot;  // a robot number
  SourceRange range;
};
struct CoordinationSetting {                                        // COORDINATION scheme [HYSTERESIS h]
  Name scheme;
  std::optional<Number> hysteresis;
  SourceRange range;
};
struct SelectionSetting { Name mode; SourceRange range; };          // SELECTION best|weighted
struct Forbid { Name from, to; SourceRange range; };                // FORBID a -> b
struct Fixed { Number robot; Name role; SourceRange range; };       // FIXED robot role
struct OutcomeLine { Name outcome; Number reward; SourceRange range; };  // OUTCOME name reward
// clang-format on

// ADAPT rule [RATE r] [BOUNDS min max], the options in any order, repeats kept for diagnostics.
struct RateOption {
  Number rate;
  SourceRange range;
};
struct BoundsOption {
  Number min, max;
  SourceRange range;
};
struct AdaptSetting {
  Name rule;
  std::vector<RateOption> rates;
  std::vector<BoundsOption> bounds;
  SourceRange range;
};

// One source file's declarations, each list in source order.
struct Playbook {
  diag::FileId file = 0;
  std::vector<Play> plays;
  std::vector<Predicate> predicates;
  std::vector<Role> roles;
  std::vector<TeamSetting> teams;
  std::vector<DefaultSetting> defaults;
  std::vector<CommTimeoutSetting> comm_timeouts;
  std::vector<LeaderSetting> leaders;
  std::vector<CoordinationSetting> coordinations;
  std::vector<SelectionSetting> selections;
  std::vector<AdaptSetting> adapts;
  std::vector<OutcomeLine> outcomes;
  std::vector<Forbid> forbids;
  std::vector<Fixed> fixeds;
};

}  // namespace huddle::ast
