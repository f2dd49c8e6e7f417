#include "compiler/lower/lower.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "compiler/sema/postorder.h"

namespace huddle::lower {
namespace {

using ir::Op;
using sema::ExprInfo;

bool is_ordering(Op op) { return op == Op::Lt || op == Op::Le || op == Op::Gt || op == Op::Ge; }

class Lowerer {
 public:
  explicit Lowerer(const sema::SemanticModel& model) : model_(model) {
    // The IR lists predicates in evaluation order; references are renumbered to match.
    ir_predicate_.assign(model.scope.predicates.size(), -1);
    for (std::size_t i = 0; i < model.predicate_order.size(); ++i) {
      ir_predicate_[static_cast<std::size_t>(model.predicate_order[i])] =
          static_cast<std::int32_t>(i);
    }
  }

  // playbook : declaration* EOF
  ir::Playbook playbook(std::string_view source_path) {
    const sema::Settings& settings = model_.settings;
    ir::Playbook out;
    out.source = std::string(file_name(source_path));
    out.team_size = settings.team_size;
    out.default_play = settings.default_play;
    out.comm_timeout = settings.comm_timeout;
    out.fixed_leader = settings.fixed_leader;
    out.scheme = settings.scheme;
    out.greedy_hysteresis = settings.greedy_hysteresis;
    out.selection = settings.selection;
    out.adaptation = settings.adaptation;
    for (ir::Outcome& outcome : out.adaptation.outcomes) {
      if (outcome.kind == ir::OutcomeKind::Predicate) {
        outcome.predicate = ir_predicate_[static_cast<std::size_t>(outcome.predicate)];
      }
    }

    out.fixed = settings.fixed;
    std::stable_sort(out.fixed.begin(), out.fixed.end(),
                     [](const ir::Fixed& a, const ir::Fixed& b) { return a.robot < b.robot; });

    out.forbidden = settings.forbids;
    const auto key = [](const ir::Forbid& f) { return std::pair(f.from, f.to); };
    std::sort(out.forbidden.begin(), out.forbidden.end(),
              [&](const ir::Forbid& a, const ir::Forbid& b) { return key(a) < key(b); });
    out.forbidden.erase(
        std::unique(out.forbidden.begin(), out.forbidden.end(),
                    [&](const ir::Forbid& a, const ir::Forbid& b) { return key(a) == key(b); }),
        out.forbidden.end());

    out.predicates.reserve(model_.predicate_order.size());
    for (const std::int32_t slot : model_.predicate_order)
      out.predicates.push_back(predicate(slot));
    out.roles.reserve(model_.scope.roles.size());
    for (std::size_t slot = 0; slot < model_.scope.roles.size(); ++slot) {
      out.roles.push_back(role(slot));
    }
    out.plays.reserve(model_.scope.plays.size());
    for (std::size_t slot = 0; slot < model_.scope.plays.size(); ++slot) {
      out.plays.push_back(play(slot));
    }
    return out;
  }

 private:
  // expr … primary: one tape, operands before the node that reads them. A comparison on a
  // continuous feature gets the predicate's band and a state slot of its own.
  ir::Expr expression(const ast::Expr& root, double band) const {
    ir::Expr out;
    std::vector<std::int32_t> pending;  // tape indices of operands not yet read
    sema::for_each_postorder(root, [&](const ast::Expr& e) {
      const ExprInfo& x = model_.info(e);
      ir::Node node;
      node.op = x.op;
      node.type = sema::value_type(x.type);
      const std::size_t arity = e.args.size();
      const std::size_t first = pending.size() - arity;
      if (arity > 0) node.a = pending[first];
      if (arity > 1) node.b = pending[first + 1];
      if (arity > 2) node.c = pending[first + 2];
      pending.resize(first);
      switch (x.op) {
        case Op::Constant:
          node.constant = x.constant;
          break;
        case Op::Feature:
          node.feature = x.feature;
          break;
        case Op::Predicate:
          node.index = ir_predicate_[static_cast<std::size_t>(x.predicate)];
          break;
        default:
          break;
      }
      if (band > 0 && is_ordering(x.op) && x.continuous != nullptr) {
        node.band = band;
        node.slot = out.state_slots++;
      }
      pending.push_back(static_cast<std::int32_t>(out.nodes.size()));
      out.nodes.push_back(node);
    });
    out.type = out.nodes.back().type;
    return out;
  }

  // predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*
  ir::Predicate predicate(std::int32_t slot) const {
    const ast::Predicate& decl = *model_.scope.predicates[static_cast<std::size_t>(slot)];
    const sema::PredicateInfo& info = model_.predicates[static_cast<std::size_t>(slot)];
    ir::Predicate out;
    out.name = decl.name.text;
    out.expr = expression(decl.expr, info.hysteresis);
    out.hysteresis = info.hysteresis;
    out.hold = info.hold;
    return out;
  }

  // The utility of a role without UTILITY: `-timeToBall`, the robot closest to the ball first.
  static ir::Expr default_utility() {
    ir::Expr out;
    ir::Node time;
    time.op = Op::Feature;
    time.type = ir::ValueType::Number;
    time.feature = ir::Feature::TimeToBall;
    ir::Node negate;
    negate.op = Op::Neg;
    negate.type = ir::ValueType::Number;
    negate.a = 0;
    out.nodes = {time, negate};
    out.type = ir::ValueType::Number;
    return out;
  }

  // roleDecl : ROLE NAME roleClause*
  ir::Role role(std::size_t slot) const {
    const sema::RoleInfo& info = model_.roles[slot];
    ir::Role out;
    out.name = model_.scope.roles[slot]->name.text;
    out.behavior = info.behavior;
    out.region = info.region;
    out.utility = info.utility != nullptr ? expression(*info.utility, 0) : default_utility();
    return out;
  }

  std::int32_t role_index(const ast::Name& name) const { return model_.scope.find_role(name.text); }

  // playDecl : PLAY NAME playDirective*
  ir::Play play(std::size_t slot) const {
    const ast::Play& decl = *model_.scope.plays[slot];
    const sema::PlayInfo& info = model_.plays[slot];
    ir::Play out;
    out.name = decl.name.text;
    out.weight = info.weight;
    out.duration = info.duration;
    out.applicable.reserve(decl.applicable.size());
    for (const ast::Applicable& line : decl.applicable) {
      std::vector<ir::Literal> conjunction;
      conjunction.reserve(line.literals.size());
      for (const ast::Literal& literal : line.literals) {
        const std::int32_t predicate = model_.scope.find_predicate(literal.predicate.text);
        conjunction.push_back(
            {ir_predicate_[static_cast<std::size_t>(predicate)], literal.negated});
      }
      out.applicable.push_back(std::move(conjunction));
    }
    const auto robots = static_cast<std::size_t>(model_.settings.assignable);
    out.roles_for_count.reserve(robots);
    if (info.order != nullptr) {
      // ORDER r1 … rm: the priority sequence; k robots fill its first k roles.
      out.form = ir::RoleForm::Order;
      out.order.reserve(info.order->roles.size());
      for (const ast::Name& name : info.order->roles) out.order.push_back(role_index(name));
      for (std::size_t k = 1; k <= robots; ++k) {
        out.roles_for_count.emplace_back(out.order.begin(),
                                         out.order.begin() + static_cast<std::ptrdiff_t>(k));
      }
      return out;
    }
    // ROLES k r1 … rk, one per count.
    out.form = ir::RoleForm::Roles;
    for (std::size_t k = 1; k <= robots; ++k) {
      std::vector<std::int32_t> roles;
      const ast::RolesDirective* directive = info.roles_by_count[k];
      roles.reserve(directive->roles.size());
      for (const ast::Name& name : directive->roles) roles.push_back(role_index(name));
      out.roles_for_count.push_back(std::move(roles));
    }
    return out;
  }

  const sema::SemanticModel& model_;
  std::vector<std::int32_t> ir_predicate_;  // scope index -> IR index
};

}  // namespace

std::string_view file_name(std::string_view path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

ir::Playbook lower(const sema::SemanticModel& model, std::string_view source_path) {
  return Lowerer(model).playbook(source_path);
}

}  // namespace huddle::lower
