#include "compiler/sema/types.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "compiler/sema/postorder.h"
#include "ir/features.h"

namespace huddle::sema {
namespace {

using diag::DiagKind;
using ir::Op;

constexpr Type N = Type::Number;
constexpr Type B = Type::Boolean;
constexpr Type P = Type::Point;
constexpr Type Any = Type::Error;

constexpr std::array kFunctions = {
    FunctionInfo{"distance", Op::Distance, 2, {P, P, Any}, N},
    FunctionInfo{"abs", Op::Abs, 1, {N, Any, Any}, N},
    FunctionInfo{"min", Op::Min, 2, {N, N, Any}, N},
    FunctionInfo{"max", Op::Max, 2, {N, N, Any}, N},
    FunctionInfo{"clamp", Op::Clamp, 3, {N, N, N}, N},
    FunctionInfo{"if", Op::If, 3, {B, Any, Any}, Any},
    FunctionInfo{"point", Op::MakePoint, 2, {N, N, Any}, P},
};

bool is_comparison(Op op) {
  return op == Op::Lt || op == Op::Le || op == Op::Gt || op == Op::Ge || op == Op::Eq ||
         op == Op::Ne;
}

// The continuous feature a node passes on to its parent: none through a comparison or a logical
// operator, whose boolean result is where the instability shows (and is reported).
const ir::FeatureInfo* carried(const ExprInfo& info) {
  if (is_comparison(info.op) || info.op == Op::And || info.op == Op::Or || info.op == Op::Not) {
    return nullptr;
  }
  return info.continuous;
}

// binary operators as written, with their op and the operand type they require (Error: the
// operands of `==`/`!=`, which must agree) and their result.
struct BinaryInfo {
  std::string_view text;
  Op op;
  Type operands;
  Type result;
};

constexpr std::array kBinaries = {
    BinaryInfo{"and", Op::And, B, B}, BinaryInfo{"or", Op::Or, B, B},
    BinaryInfo{"+", Op::Add, N, N},   BinaryInfo{"-", Op::Sub, N, N},
    BinaryInfo{"*", Op::Mul, N, N},   BinaryInfo{"/", Op::Div, N, N},
    BinaryInfo{"<", Op::Lt, N, B},    BinaryInfo{"<=", Op::Le, N, B},
    BinaryInfo{">", Op::Gt, N, B},    BinaryInfo{">=", Op::Ge, N, B},
    BinaryInfo{"==", Op::Eq, Any, B}, BinaryInfo{"!=", Op::Ne, Any, B},
};

const BinaryInfo* find_binary(std::string_view text) {
  for (const BinaryInfo& binary : kBinaries) {
    if (binary.text == text) return &binary;
  }
  return nullptr;
}

// The feature `object.member`, found without building the dotted name.
const ir::FeatureInfo* find_member(std::string_view object, std::string_view member) {
  for (const ir::FeatureInfo& feature : ir::all_features()) {
    const std::string_view full = feature.name;
    if (full.size() == object.size() + 1 + member.size() && full.starts_with(object) &&
        full[object.size()] == '.' && full.ends_with(member)) {
      return &feature;
    }
  }
  return nullptr;
}

double divide(double a, double b) { return b == 0 ? 0 : a / b; }

class ExprChecker {
 public:
  ExprChecker(ExprContext context, SemanticModel& model, std::vector<std::int32_t>* depends_on,
              diag::Diagnostics& diagnostics)
      : context_(context), model_(model), depends_on_(depends_on), diagnostics_(diagnostics) {}

  Type check(const ast::Expr& root) {
    for_each_postorder(root, [this](const ast::Expr& e) { visit(e); });
    return model_.exprs.at(&root).type;
  }

 private:
  // expr, andExpr, notExpr, comparison, additive, multiplicative, unary, primary: one node,
  // whose operands have been visited.
  void visit(const ast::Expr& e) {
    ExprInfo info;
    switch (e.kind) {
      case ast::Expr::Kind::Number:
        info.type = Type::Number;
        info.op = Op::Constant;
        info.constant = e.number;
        info.folded = true;
        info.folded_value = e.number;
        break;
      case ast::Expr::Kind::Bool:
        info.type = Type::Boolean;
        info.op = Op::Constant;
        info.constant = e.boolean ? 1 : 0;
        break;
      case ast::Expr::Kind::Name:
        info = name(e);
        break;
      case ast::Expr::Kind::Member:
        info = member(e);
        break;
      case ast::Expr::Kind::Call:
        info = call(e);
        break;
      case ast::Expr::Kind::Unary:
        info = unary(e);
        break;
      case ast::Expr::Kind::Binary:
        info = binary(e);
        break;
      case ast::Expr::Kind::Error:
        break;  // reported by the parser
    }
    model_.exprs.insert_or_assign(&e, info);
  }

  const ExprInfo& operand(const ast::Expr& e, std::size_t i) const {
    return model_.exprs.at(&e.args[i]);
  }

  // True when `found` is `expected` or an error already reported; otherwise reports PB401 at
  // `at`, describing the operand as `what()` ("left operand of `<`").
  template <class What>
  bool expect(const ast::Expr& at, Type found, Type expected, What&& what) {
    if (found == Type::Error || found == expected) return true;
    diagnostics_.report(DiagKind::TypeMismatch, at.range,
                        {what(), std::string(describe(expected)), std::string(describe(found))});
    return false;
  }

  ExprInfo feature_node(const ir::FeatureInfo& feature, diag::SourceRange at) {
    ExprInfo info;
    info.type = feature.type == ir::ValueType::Number    ? Type::Number
                : feature.type == ir::ValueType::Boolean ? Type::Boolean
                : feature.type == ir::ValueType::Point   ? Type::Point
                                                         : Type::Possession;
    info.op = Op::Feature;
    info.feature = feature.feature;
    if (feature.robot_only && context_ == ExprContext::Predicate) {
      diagnostics_.report(DiagKind::RobotFeatureOutsideUtility, at, {std::string(feature.name)});
    } else if (feature.variation == ir::Variation::Continuous) {
      info.continuous = &feature;
    }
    return info;
  }

  // primary : NAME  (a feature, a possession constant or a predicate)
  ExprInfo name(const ast::Expr& e) {
    if (const ir::FeatureInfo* f = ir::find_feature(e.name)) return feature_node(*f, e.name_range);
    ExprInfo info;
    if (const ir::PossessionInfo* possession = ir::find_possession(e.name)) {
      info.type = Type::Possession;
      info.op = Op::Constant;
      info.constant = static_cast<double>(possession->value);
      return info;
    }
    if (const std::int32_t predicate = model_.scope.find_predicate(e.name); predicate >= 0) {
      info.type = Type::Boolean;
      info.op = Op::Predicate;
      info.predicate = predicate;
      if (depends_on_ != nullptr) depends_on_->push_back(predicate);
      return info;
    }
    diagnostics_.report(DiagKind::UnknownName, e.name_range, {e.name});
    return info;
  }

  // primary : NAME DOT NAME
  ExprInfo member(const ast::Expr& e) {
    if (const ir::FeatureInfo* f = find_member(e.name, e.member)) return feature_node(*f, e.range);
    const bool known_object = is_object(e.name) || ir::find_feature(e.name) != nullptr ||
                              ir::find_possession(e.name) != nullptr ||
                              model_.scope.find_predicate(e.name) >= 0;
    if (known_object) {
      diagnostics_.report(DiagKind::UnknownMember, e.name_range, {e.name, e.member});
    } else {
      // The object's own range: names are ASCII, so it spans as many columns as bytes.
      diag::SourceRange object = e.range;
      object.end_line = object.line;
      object.end_column = object.column + static_cast<std::uint32_t>(e.name.size());
      diagnostics_.report(DiagKind::UnknownName, object, {e.name});
    }
    return ExprInfo{};
  }

  // primary : NAME LPAREN (expr (COMMA expr)*)? RPAREN
  ExprInfo call(const ast::Expr& e) {
    ExprInfo info;
    const FunctionInfo* function = find_function(e.name);
    if (function == nullptr) {
      diagnostics_.report(DiagKind::UnknownFunction, e.name_range, {e.name});
      return info;
    }
    info.op = function->op;
    info.type = function->result;
    if (e.args.size() != static_cast<std::size_t>(function->arity)) {
      diagnostics_.report(DiagKind::WrongArgumentCount, e.range,
                          {e.name, std::to_string(function->arity), std::to_string(e.args.size())});
      return info;
    }
    bool ok = true;
    for (std::size_t i = 0; i < e.args.size(); ++i) {
      const Type expected = function->parameters[i];
      if (expected == Any) continue;
      ok &= expect(e.args[i], operand(e, i).type, expected,
                   [&] { return "argument " + std::to_string(i + 1) + " of `" + e.name + "`"; });
    }
    if (function->op == Op::If) {
      const Type then_type = operand(e, 1).type;
      const Type else_type = operand(e, 2).type;
      if (then_type == Type::Error) {
        info.type = else_type;
      } else {
        info.type = then_type;
        ok &= expect(e.args[2], else_type, then_type,
                     [] { return std::string("argument 3 of `if`"); });
      }
    }
    for (std::size_t i = 0; i < e.args.size() && info.continuous == nullptr; ++i) {
      info.continuous = carried(operand(e, i));
    }
    // Literal arithmetic folds, so that `clamp(2 * 60, 0, 300)` still reads as a constant.
    bool all_folded = ok && function->result == Type::Number;
    for (std::size_t i = 0; i < e.args.size(); ++i) all_folded &= operand(e, i).folded;
    if (all_folded) {
      const double a = operand(e, 0).folded_value;
      const double b = e.args.size() > 1 ? operand(e, 1).folded_value : 0;
      const double c = e.args.size() > 2 ? operand(e, 2).folded_value : 0;
      switch (function->op) {
        case Op::Abs:
          info.folded = true;
          info.folded_value = std::fabs(a);
          break;
        case Op::Min:
          info.folded = true;
          info.folded_value = std::min(a, b);
          break;
        case Op::Max:
          info.folded = true;
          info.folded_value = std::max(a, b);
          break;
        case Op::Clamp:
          info.folded = true;
          info.folded_value = std::max(b, std::min(a, c));
          break;
        default:
          break;
      }
    }
    return info;
  }

  // notExpr : NOT notExpr ;  unary : MINUS unary
  ExprInfo unary(const ast::Expr& e) {
    ExprInfo info;
    if (e.args.size() != 1) return info;
    const ExprInfo& arg = operand(e, 0);
    if (e.op == "not") {
      info.op = Op::Not;
      info.type = Type::Boolean;
      expect(e.args[0], arg.type, Type::Boolean, [] { return std::string("operand of `not`"); });
      return info;
    }
    info.op = Op::Neg;
    info.type = Type::Number;
    if (expect(e.args[0], arg.type, Type::Number, [] { return std::string("operand of `-`"); })) {
      info.continuous = carried(arg);
      info.folded = arg.folded;
      info.folded_value = -arg.folded_value;
    }
    return info;
  }

  // expr : andExpr (OR andExpr)* ;  andExpr : notExpr (AND notExpr)* ;
  // comparison : additive (compareOp additive)? ;  additive, multiplicative: (op operand)*
  ExprInfo binary(const ast::Expr& e) {
    ExprInfo info;
    const BinaryInfo* binary = find_binary(e.op);
    if (binary == nullptr || e.args.size() != 2) return info;  // the parser builds no other
    info.op = binary->op;
    info.type = binary->result;
    const ExprInfo& left = operand(e, 0);
    const ExprInfo& right = operand(e, 1);
    bool ok = true;
    if (binary->operands == Any) {
      // == and != compare two numbers, booleans or possessions.
      if (left.type == Type::Point) {
        diagnostics_.report(
            DiagKind::TypeMismatch, e.args[0].range,
            {"left operand of `" + e.op + "`", "a number, a boolean or a possession", "a point"});
        ok = false;
      } else if (left.type != Type::Error) {
        ok = expect(e.args[1], right.type, left.type,
                    [&] { return "right operand of `" + e.op + "`"; });
      }
    } else {
      ok &= expect(e.args[0], left.type, binary->operands,
                   [&] { return "left operand of `" + e.op + "`"; });
      ok &= expect(e.args[1], right.type, binary->operands,
                   [&] { return "right operand of `" + e.op + "`"; });
    }
    if (!ok) return info;
    info.continuous = carried(left) != nullptr ? carried(left) : carried(right);
    if (binary->result == Type::Number && left.folded && right.folded) {
      const double a = left.folded_value;
      const double b = right.folded_value;
      info.folded = true;
      switch (binary->op) {
        case Op::Add:
          info.folded_value = a + b;
          break;
        case Op::Sub:
          info.folded_value = a - b;
          break;
        case Op::Mul:
          info.folded_value = a * b;
          break;
        default:
          info.folded_value = divide(a, b);
          break;
      }
    }
    return info;
  }

  ExprContext context_;
  SemanticModel& model_;
  std::vector<std::int32_t>* depends_on_;
  diag::Diagnostics& diagnostics_;
};

}  // namespace

std::span<const FunctionInfo> all_functions() { return kFunctions; }

bool is_object(std::string_view name) {
  for (const ir::FeatureInfo& feature : ir::all_features()) {
    const std::string_view full = feature.name;
    if (full.size() > name.size() && full[name.size()] == '.' && full.starts_with(name)) {
      return true;
    }
  }
  return false;
}

const FunctionInfo* find_function(std::string_view name) {
  for (const FunctionInfo& function : kFunctions) {
    if (function.name == name) return &function;
  }
  return nullptr;
}

Type check_expression(const ast::Expr& root, ExprContext context, SemanticModel& model,
                      std::vector<std::int32_t>* depends_on, diag::Diagnostics& diagnostics) {
  return ExprChecker(context, model, depends_on, diagnostics).check(root);
}

}  // namespace huddle::sema
