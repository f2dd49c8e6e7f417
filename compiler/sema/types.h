// The expression type checker: resolves every name of an expression (features, possession
// constants, predicates, functions) and gives every node a type (docs/language.md, Expressions).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"
#include "compiler/syntax/ast.h"
#include "ir/ir.h"

namespace huddle::sema {

// The functions an expression can call. They are part of the language, not of the IR's feature
// table: each lowers to one op.
struct FunctionInfo {
  std::string_view name;
  ir::Op op;
  int arity;
  // The parameters' types; Error means any type (the branches of `if`, which must agree).
  std::array<Type, 3> parameters;
  Type result;  // Error for `if`: the type of its branches
};

std::span<const FunctionInfo> all_functions();
const FunctionInfo* find_function(std::string_view name);  // nullptr when unknown

// True for what comes before the dot of a member feature: `ball` of `ball.x`, `field`, `self`.
bool is_object(std::string_view name);

// Where an expression is written: robot features are allowed only in a utility.
enum class ExprContext : std::uint8_t { Predicate, Utility };

// Checks the expression `root`, records an ExprInfo for each of its nodes in `model.exprs` and
// returns the type of the whole. Each predicate the expression reads is appended to
// `depends_on` when it is not null. Reports unknown names, members and functions (PB205, PB406,
// PB206), wrong argument counts (PB402), type errors (PB401) and robot features outside a
// utility (PB403); a node whose error is reported gets Type::Error and silences its parents.
Type check_expression(const ast::Expr& root, ExprContext context, SemanticModel& model,
                      std::vector<std::int32_t>* depends_on, diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
