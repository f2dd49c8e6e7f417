#include "ir/validate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "ir/features.h"
#include "ir/names.h"

namespace huddle::ir {

std::string IrError::to_string() const {
  return pointer.empty() ? message : pointer + ": " + message;
}

void add_ir_error(std::vector<IrError>& errors, std::string pointer, std::string message) {
  if (errors.size() > kMaxIrErrors) return;
  if (errors.size() == kMaxIrErrors) {
    errors.push_back({"", "too many errors; stopped after " + std::to_string(kMaxIrErrors)});
    return;
  }
  errors.push_back({std::move(pointer), std::move(message)});
}

std::string escape_pointer_token(std::string_view token) {
  std::string escaped;
  escaped.reserve(token.size());
  for (char c : token) {
    if (c == '~') {
      escaped += "~0";
    } else if (c == '/') {
      escaped += "~1";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

namespace {

// The shortest text that reads back as the same double.
std::string number_text(double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string ticked(std::string_view text) { return "`" + std::string(text) + "`"; }

std::string at(const std::string& pointer, std::string_view key) {
  return pointer + "/" + std::string(key);
}
std::string at(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

// What an expression may contain depends on where it is.
struct ExprContext {
  ValueType result;         // the type the expression must have
  std::int32_t predicates;  // Predicate nodes may read predicates[0 .. predicates)
  bool in_predicate;        // for the wording of an out-of-range predicate index
  bool robot_features;      // Self*, TimeToBall allowed (a role's utility)
  bool hysteresis;          // comparisons may carry a band (a predicate's expression)
};

class Validator {
 public:
  explicit Validator(const Playbook& playbook) : playbook_(playbook) {}

  std::vector<IrError> run() {
    if (playbook_.ir_version != kIrVersion) {
      error("/ir_version", "ir_version " + std::to_string(playbook_.ir_version) +
                               " is not supported (this build reads " + std::to_string(kIrVersion) +
                               ")");
      return std::move(errors_);
    }
    check_header();
    check_predicates();
    check_roles();
    check_fixed();
    check_plays();
    check_forbidden();
    check_adaptation();
    return std::move(errors_);
  }

 private:
  void error(std::string pointer, std::string message) {
    add_ir_error(errors_, std::move(pointer), std::move(message));
  }

  bool team_size_valid() const {
    return playbook_.team_size >= 1 && playbook_.team_size <= kMaxTeamSize;
  }

  // Whether the playbook has an index in 0..count-1, and an error naming it when not.
  bool check_index(const std::string& pointer, std::int32_t index, std::size_t count,
                   std::string_view what, std::string_view plural) {
    if (index >= 0 && static_cast<std::size_t>(index) < count) return true;
    error(pointer, std::string(what) + " index " + std::to_string(index) + " out of range (" +
                       std::to_string(count) + " " + std::string(plural) + ")");
    return false;
  }

  void check_finite(const std::string& pointer, double value, std::string_view what) {
    if (!std::isfinite(value)) error(pointer, std::string(what) + " must be a finite number");
  }

  void check_non_negative(const std::string& pointer, double value, std::string_view what) {
    if (!std::isfinite(value) || value < 0) {
      error(pointer,
            std::string(what) + " must be a finite number >= 0, found " + number_text(value));
    }
  }

  void check_name(const std::string& pointer, const std::string& name,
                  std::unordered_map<std::string_view, std::size_t>& seen, std::string_view kind,
                  std::size_t index) {
    if (name.empty()) {
      error(pointer, std::string(kind) + " name must not be empty");
      return;
    }
    auto [it, inserted] = seen.emplace(name, index);
    if (!inserted) {
      error(pointer, ticked(name) + " already names " + std::string(kind) + " " +
                         std::to_string(it->second));
    }
  }

  void check_header() {
    const std::string& source = playbook_.source;
    if (source.find('/') != std::string::npos || source.find('\\') != std::string::npos) {
      error("/source", "must be a file name without folders, found " + ticked(source));
    }
    if (!team_size_valid()) {
      error("/team_size", "team_size " + std::to_string(playbook_.team_size) + " out of range 1.." +
                              std::to_string(kMaxTeamSize));
    }
    if (!is_valid(playbook_.scheme)) error("/scheme", "unknown coordination scheme");
    if (!playbook_.plays.empty()) {
      check_index("/default_play", playbook_.default_play, playbook_.plays.size(), "play", "plays");
    }
    if (!std::isfinite(playbook_.comm_timeout) || playbook_.comm_timeout <= 0) {
      error("/comm_timeout", "comm_timeout must be a finite number of seconds > 0, found " +
                                 number_text(playbook_.comm_timeout));
    }
    // 0 is the election; a robot number is the fixed leader.
    if (playbook_.fixed_leader < 0 || playbook_.fixed_leader > playbook_.team_size) {
      error("/fixed_leader", "fixed_leader " + std::to_string(playbook_.fixed_leader) +
                                 " out of range 0..team_size (" +
                                 std::to_string(playbook_.team_size) + ")");
    }
    check_non_negative("/greedy_hysteresis", playbook_.greedy_hysteresis, "greedy_hysteresis");
  }

  void check_predicates() {
    std::unordered_map<std::string_view, std::size_t> names;
    for (std::size_t i = 0; i < playbook_.predicates.size(); ++i) {
      const Predicate& predicate = playbook_.predicates[i];
      const std::string pointer = at("/predicates", i);
      check_name(at(pointer, "name"), predicate.name, names, "predicate", i);
      check_non_negative(at(pointer, "hysteresis"), predicate.hysteresis, "hysteresis");
      check_non_negative(at(pointer, "hold"), predicate.hold, "hold");
      check_expr(at(pointer, "expr"), predicate.expr,
                 ExprContext{ValueType::Boolean, static_cast<std::int32_t>(i), true, false, true});
    }
  }

  void check_roles() {
    std::unordered_map<std::string_view, std::size_t> names;
    const auto predicate_count = static_cast<std::int32_t>(playbook_.predicates.size());
    for (std::size_t i = 0; i < playbook_.roles.size(); ++i) {
      const Role& role = playbook_.roles[i];
      const std::string pointer = at("/roles", i);
      check_name(at(pointer, "name"), role.name, names, "role", i);
      if (!is_valid(role.behavior)) error(at(pointer, "behavior"), "unknown behavior");
      check_region(at(pointer, "region"), role.region);
      check_expr(at(pointer, "utility"), role.utility,
                 ExprContext{ValueType::Number, predicate_count, false, true, false});
    }
  }

  void check_region(const std::string& pointer, const Region& region) {
    const double values[] = {region.x0, region.y0, region.x1, region.y1};
    for (double value : values) {
      if (!std::isfinite(value) || value < -1 || value > 1) {
        error(pointer,
              "region coordinates must be finite numbers in -1..1, found " + number_text(value));
        return;
      }
    }
    if (!(region.x0 < region.x1)) {
      error(pointer, "region needs x0 < x1, found x0 " + number_text(region.x0) + " and x1 " +
                         number_text(region.x1));
    }
    if (!(region.y0 < region.y1)) {
      error(pointer, "region needs y0 < y1, found y0 " + number_text(region.y0) + " and y1 " +
                         number_text(region.y1));
    }
  }

  void check_fixed() {
    std::int32_t previous = 0;
    for (std::size_t i = 0; i < playbook_.fixed.size(); ++i) {
      const Fixed& fixed = playbook_.fixed[i];
      const std::string pointer = at("/fixed", i);
      if (fixed.robot < 1 || fixed.robot > playbook_.team_size) {
        error(at(pointer, "robot"), "robot " + std::to_string(fixed.robot) + " out of range 1.." +
                                        std::to_string(playbook_.team_size) + " (team_size)");
      } else if (fixed.robot <= previous) {
        error(at(pointer, "robot"), "robot " + std::to_string(fixed.robot) +
                                        " listed after robot " + std::to_string(previous) +
                                        " (fixed is sorted by robot, each robot once)");
      }
      previous = std::max(previous, fixed.robot);
      check_index(at(pointer, "role"), fixed.role, playbook_.roles.size(), "role", "roles");
    }
  }

  void check_plays() {
    if (playbook_.plays.empty()) {
      error("/plays", "a playbook needs at least one play");
      return;
    }
    // Robots the plays' roles are assigned to; unknown when the team itself is invalid.
    const bool assignable_known =
        team_size_valid() &&
        playbook_.fixed.size() <= static_cast<std::size_t>(playbook_.team_size);
    const std::size_t assignable =
        assignable_known ? static_cast<std::size_t>(playbook_.team_size) - playbook_.fixed.size()
                         : 0;
    std::unordered_map<std::string_view, std::size_t> names;
    for (std::size_t i = 0; i < playbook_.plays.size(); ++i) {
      const Play& play = playbook_.plays[i];
      const std::string pointer = at("/plays", i);
      check_name(at(pointer, "name"), play.name, names, "play", i);
      check_finite(at(pointer, "weight"), play.weight, "weight");
      check_non_negative(at(pointer, "duration"), play.duration, "duration");
      check_applicable(at(pointer, "applicable"), play.applicable);
      check_roles_of(pointer, play, assignable_known, assignable);
    }
  }

  void check_applicable(const std::string& pointer,
                        const std::vector<std::vector<Literal>>& applicable) {
    for (std::size_t c = 0; c < applicable.size(); ++c) {
      const std::string conjunction = at(pointer, c);
      if (applicable[c].empty()) {
        error(conjunction, "an applicability conjunction needs at least one literal");
      }
      for (std::size_t l = 0; l < applicable[c].size(); ++l) {
        check_index(at(at(conjunction, l), "predicate"), applicable[c][l].predicate,
                    playbook_.predicates.size(), "predicate", "predicates");
      }
    }
  }

  void check_roles_of(const std::string& pointer, const Play& play, bool assignable_known,
                      std::size_t assignable) {
    const std::size_t role_count = playbook_.roles.size();
    if (!is_valid(play.form)) {
      error(at(pointer, "form"), "unknown role form");
      return;
    }
    const std::string order_pointer = at(pointer, "order");
    if (play.form == RoleForm::Roles) {
      if (!play.order.empty()) error(order_pointer, "a play of form `roles` has no order");
    } else {
      if (play.order.empty()) error(order_pointer, "a play of form `order` needs an order");
      for (std::size_t r = 0; r < play.order.size(); ++r) {
        check_index(at(order_pointer, r), play.order[r], role_count, "role", "roles");
      }
    }

    const std::string counts_pointer = at(pointer, "roles_for_count");
    if (assignable_known && play.roles_for_count.size() != assignable) {
      error(counts_pointer, std::to_string(play.roles_for_count.size()) + " entries, expected " +
                                std::to_string(assignable) + " (team_size " +
                                std::to_string(playbook_.team_size) + " minus " +
                                std::to_string(playbook_.fixed.size()) + " fixed robots)");
    }
    for (std::size_t k = 0; k < play.roles_for_count.size(); ++k) {
      const std::vector<std::int32_t>& roles = play.roles_for_count[k];
      const std::string row_pointer = at(counts_pointer, k);
      if (roles.size() != k + 1) {
        error(row_pointer, std::to_string(roles.size()) + " roles, expected " +
                               std::to_string(k + 1) + " (entry k-1 lists the roles for k robots)");
        continue;
      }
      bool indices_valid = true;
      for (std::size_t r = 0; r < roles.size(); ++r) {
        indices_valid &= check_index(at(row_pointer, r), roles[r], role_count, "role", "roles");
      }
      if (play.form == RoleForm::Order && indices_valid) {
        bool prefix = play.order.size() >= roles.size();
        for (std::size_t r = 0; prefix && r < roles.size(); ++r) prefix = roles[r] == play.order[r];
        if (!prefix) {
          error(row_pointer, "must be the first " + std::to_string(k + 1) +
                                 " roles of the play's order (" +
                                 std::to_string(play.order.size()) + " roles)");
        }
      }
    }
  }

  void check_forbidden() {
    const Forbid* previous = nullptr;
    for (std::size_t i = 0; i < playbook_.forbidden.size(); ++i) {
      const Forbid& forbid = playbook_.forbidden[i];
      const std::string pointer = at("/forbidden", i);
      const bool from_ok =
          check_index(at(pointer, "from"), forbid.from, playbook_.plays.size(), "play", "plays");
      const bool to_ok =
          check_index(at(pointer, "to"), forbid.to, playbook_.plays.size(), "play", "plays");
      if (from_ok && to_ok && previous != nullptr &&
          std::pair(forbid.from, forbid.to) <= std::pair(previous->from, previous->to)) {
        error(pointer, "forbidden is sorted by (from, to), each pair once; (" +
                           std::to_string(forbid.from) + ", " + std::to_string(forbid.to) +
                           ") comes after (" + std::to_string(previous->from) + ", " +
                           std::to_string(previous->to) + ")");
      }
      if (from_ok && to_ok) previous = &forbid;
    }
  }

  // Selection and adaptation: what the leader's draw and weight update assume.
  void check_adaptation() {
    const Adaptation& adaptation = playbook_.adaptation;
    if (!is_valid(playbook_.selection)) error("/selection", "unknown selection");
    const bool weighted = playbook_.selection == Selection::Weighted;
    if ((weighted || adaptation.enabled) && playbook_.scheme != Scheme::PlayBased) {
      error(weighted ? "/selection" : "/adaptation/enabled",
            std::string(weighted ? "weighted selection" : "adaptation") +
                " needs the play-based scheme (`plays`), found " + ticked(name(playbook_.scheme)));
    }
    const std::string pointer = "/adaptation";
    if (!is_valid(adaptation.rule)) error(at(pointer, "rule"), "unknown update rule");
    if (!(adaptation.rate > 0 && adaptation.rate <= 1)) {  // false for NaN too
      error(at(pointer, "rate"),
            "rate must be a number > 0 and <= 1, found " + number_text(adaptation.rate));
    }
    const bool bounds_valid = std::isfinite(adaptation.max_weight) && adaptation.min_weight > 0 &&
                              adaptation.min_weight < adaptation.max_weight;
    if (!bounds_valid) {
      error(at(pointer, "min_weight"), "bounds need 0 < min_weight < max_weight (finite), found " +
                                           number_text(adaptation.min_weight) + " and " +
                                           number_text(adaptation.max_weight));
    }
    if (adaptation.enabled) {
      if (playbook_.plays.size() > static_cast<std::size_t>(kMaxAdaptivePlays)) {
        error("/plays", std::to_string(playbook_.plays.size()) +
                            " plays; adaptation allows at most " +
                            std::to_string(kMaxAdaptivePlays));
      }
      for (std::size_t i = 0; bounds_valid && i < playbook_.plays.size(); ++i) {
        const double weight = playbook_.plays[i].weight;
        if (within_bounds(adaptation, weight)) continue;
        error(at(at("/plays", i), "weight"),
              "weight " + number_text(weight) + " outside the adaptation's bounds " +
                  number_text(adaptation.min_weight) + ".." + number_text(adaptation.max_weight));
      }
    }
    const std::string outcomes = at(pointer, "outcomes");
    std::vector<std::pair<OutcomeKind, std::int32_t>> seen;
    for (std::size_t i = 0; i < adaptation.outcomes.size(); ++i) {
      const Outcome& outcome = adaptation.outcomes[i];
      const std::string here = at(outcomes, i);
      if (!is_valid(outcome.kind)) {
        error(at(here, "kind"), "unknown outcome kind");
        continue;
      }
      if (outcome.kind == OutcomeKind::Predicate) {
        if (!check_index(at(here, "predicate"), outcome.predicate, playbook_.predicates.size(),
                         "predicate", "predicates")) {
          continue;
        }
      } else if (outcome.predicate != -1) {
        error(at(here, "predicate"), "only a `predicate` outcome names a predicate (null here)");
        continue;
      }
      check_finite(at(here, "reward"), outcome.reward, "reward");
      const std::pair key(outcome.kind, outcome.predicate);
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        error(here, "outcome " + ticked(name(outcome.kind)) +
                        (outcome.kind == OutcomeKind::Predicate
                             ? " of predicate " + std::to_string(outcome.predicate)
                             : std::string()) +
                        " listed twice");
      }
      seen.push_back(key);
    }
  }

  // --- Expressions -----------------------------------------------------------------------------

  void check_expr(const std::string& pointer, const Expr& expr, const ExprContext& context) {
    const std::string nodes_pointer = at(pointer, "nodes");
    if (expr.nodes.empty()) {
      error(nodes_pointer, "an expression needs at least one node");
      return;
    }
    if (expr.state_slots < 0 || static_cast<std::size_t>(expr.state_slots) > expr.nodes.size()) {
      error(at(pointer, "state_slots"),
            "state_slots " + std::to_string(expr.state_slots) + " out of range 0.." +
                std::to_string(expr.nodes.size()) + " (one slot at most per node)");
      return;
    }
    if (!context.hysteresis && expr.state_slots != 0) {
      error(at(pointer, "state_slots"),
            "must be 0: hysteresis is only allowed in a predicate's expression");
    }
    std::vector<bool> slot_used(static_cast<std::size_t>(expr.state_slots), false);
    for (std::size_t k = 0; k < expr.nodes.size(); ++k) {
      check_node(at(nodes_pointer, k), expr, k, context, slot_used);
    }
    for (std::size_t s = 0; s < slot_used.size(); ++s) {
      if (!slot_used[s]) {
        error(at(pointer, "state_slots"), "slot " + std::to_string(s) +
                                              " is used by no node (state_slots is " +
                                              std::to_string(expr.state_slots) + ")");
        break;
      }
    }
    const ValueType last = expr.nodes.back().type;
    if (is_valid(last) && expr.type != last) {
      error(at(pointer, "type"), "the expression's type is " + std::string(name(expr.type)) +
                                     " but its last node gives " + std::string(name(last)));
    } else if (expr.type != context.result) {
      error(at(pointer, "type"), "must be " + std::string(name(context.result)) + ", found " +
                                     std::string(name(expr.type)));
    }
  }

  void check_node(const std::string& pointer, const Expr& expr, std::size_t k,
                  const ExprContext& context, std::vector<bool>& slot_used) {
    const Node& node = expr.nodes[k];
    if (!is_valid(node.op)) {
      error(at(pointer, "op"), "unknown op");
      return;
    }
    if (!is_valid(node.type)) {
      error(at(pointer, "type"), "unknown value type");
      return;
    }
    const OpInfo& op = info(node.op);
    const std::string op_name = ticked(op.name);

    // Operands: the ones the op reads refer to earlier nodes, the others are unset.
    const std::int32_t operands[3] = {node.a, node.b, node.c};
    const char* const operand_names[3] = {"a", "b", "c"};
    bool operands_valid = true;
    for (int i = 0; i < 3; ++i) {
      const std::int32_t operand = operands[i];
      if (i < op.arity) {
        if (operand < 0 || static_cast<std::size_t>(operand) >= k) {
          error(at(pointer, operand_names[i]), "operand " + std::to_string(operand) +
                                                   " must refer to an earlier node (this is node " +
                                                   std::to_string(k) + ")");
          operands_valid = false;
        }
      } else if (operand != -1) {
        error(at(pointer, operand_names[i]),
              op_name + " has no operand `" + operand_names[i] + "` (it must be -1)");
      }
    }

    // Fields that only some ops use hold their defaults elsewhere: the JSON form leaves them out,
    // so anything else would be lost on the way through it.
    if (node.op != Op::Constant && node.constant != 0) {
      error(at(pointer, "value"), "only a `constant` node has a value");
    }
    if (node.op != Op::Feature && node.feature != Feature::Half) {
      error(at(pointer, "feature"), "only a `feature` node has a feature");
    }
    if (node.op != Op::Predicate && node.index != -1) {
      error(at(pointer, "index"), "only a `predicate` node has an index");
    }
    check_band(pointer, node, op, expr, context, slot_used);

    switch (node.op) {
      case Op::Constant:
        check_constant(pointer, node);
        return;
      case Op::Feature:
        check_feature(pointer, node, context);
        return;
      case Op::Predicate:
        check_predicate_node(pointer, node, context);
        return;
      default:
        break;
    }
    if (!operands_valid) return;

    auto operand_type = [&](int i) {
      return expr.nodes[static_cast<std::size_t>(operands[i])].type;
    };
    auto need = [&](int i, ValueType type) {
      if (operand_type(i) != type) {
        error(pointer, op_name + " needs a " + std::string(name(type)) + " as operand `" +
                           operand_names[i] + "`, node " + std::to_string(operands[i]) + " gives " +
                           std::string(name(operand_type(i))));
      }
    };
    ValueType result = ValueType::Number;
    switch (node.op) {
      case Op::Not:
        need(0, ValueType::Boolean);
        result = ValueType::Boolean;
        break;
      case Op::And:
      case Op::Or:
        need(0, ValueType::Boolean);
        need(1, ValueType::Boolean);
        result = ValueType::Boolean;
        break;
      case Op::Neg:
      case Op::Abs:
        need(0, ValueType::Number);
        break;
      case Op::Add:
      case Op::Sub:
      case Op::Mul:
      case Op::Div:
      case Op::Min:
      case Op::Max:
        need(0, ValueType::Number);
        need(1, ValueType::Number);
        break;
      case Op::Lt:
      case Op::Le:
      case Op::Gt:
      case Op::Ge:
        need(0, ValueType::Number);
        need(1, ValueType::Number);
        result = ValueType::Boolean;
        break;
      case Op::Eq:
      case Op::Ne:
        if (operand_type(0) == ValueType::Point) {
          error(pointer, op_name + " compares numbers, booleans or possessions, not points");
        } else {
          need(1, operand_type(0));
        }
        result = ValueType::Boolean;
        break;
      case Op::Clamp:
        need(0, ValueType::Number);
        need(1, ValueType::Number);
        need(2, ValueType::Number);
        break;
      case Op::If:
        need(0, ValueType::Boolean);
        need(2, operand_type(1));
        result = operand_type(1);
        break;
      case Op::MakePoint:
        need(0, ValueType::Number);
        need(1, ValueType::Number);
        result = ValueType::Point;
        break;
      case Op::Distance:
        need(0, ValueType::Point);
        need(1, ValueType::Point);
        break;
      case Op::Constant:
      case Op::Feature:
      case Op::Predicate:
        break;
    }
    check_result(pointer, node, result);
  }

  void check_result(const std::string& pointer, const Node& node, ValueType result) {
    if (node.type != result) {
      error(at(pointer, "type"), ticked(name(node.op)) + " gives a " + std::string(name(result)) +
                                     ", not a " + std::string(name(node.type)));
    }
  }

  void check_band(const std::string& pointer, const Node& node, const OpInfo& op, const Expr& expr,
                  const ExprContext& context, std::vector<bool>& slot_used) {
    if (!op.comparison) {
      if (node.band != 0) error(at(pointer, "band"), "only lt, le, gt and ge take a band");
      if (node.slot != -1)
        error(at(pointer, "slot"), "only lt, le, gt and ge with a band take a slot");
      return;
    }
    if (!std::isfinite(node.band) || node.band < 0) {
      error(at(pointer, "band"),
            "band must be a finite number >= 0, found " + number_text(node.band));
      return;
    }
    if (node.band == 0) {
      if (node.slot != -1) error(at(pointer, "slot"), "a comparison without a band takes no slot");
      return;
    }
    if (!context.hysteresis) {
      error(at(pointer, "band"), "hysteresis is only allowed in a predicate's expression");
      return;
    }
    if (node.slot < 0 || node.slot >= expr.state_slots) {
      error(at(pointer, "slot"), "slot " + std::to_string(node.slot) + " out of range (" +
                                     std::to_string(expr.state_slots) + " state slots)");
      return;
    }
    const auto slot = static_cast<std::size_t>(node.slot);
    if (slot_used[slot]) {
      error(at(pointer, "slot"), "slot " + std::to_string(node.slot) +
                                     " is already used by an earlier node of this expression");
    }
    slot_used[slot] = true;
  }

  void check_constant(const std::string& pointer, const Node& node) {
    const double value = node.constant;
    switch (node.type) {
      case ValueType::Number:
        if (!std::isfinite(value)) error(at(pointer, "value"), "a number constant must be finite");
        break;
      case ValueType::Boolean:
        if (value != 0 && value != 1) {
          error(at(pointer, "value"), "a boolean constant is 0 or 1, found " + number_text(value));
        }
        break;
      case ValueType::Possession:
        if (value != 0 && value != 1 && value != 2) {
          error(at(pointer, "value"),
                "a possession constant is 0 (none), 1 (ours) or 2 (theirs), found " +
                    number_text(value));
        }
        break;
      case ValueType::Point:
        error(at(pointer, "type"), "a constant cannot be a point (build one with `point`)");
        break;
    }
  }

  void check_feature(const std::string& pointer, const Node& node, const ExprContext& context) {
    if (!is_valid(node.feature)) {
      error(at(pointer, "feature"), "unknown feature");
      return;
    }
    const FeatureInfo& feature = info(node.feature);
    if (feature.robot_only && !context.robot_features) {
      error(at(pointer, "feature"),
            ticked(feature.name) + " describes a robot and is only allowed in a role's utility");
    }
    if (node.type != feature.type) {
      error(at(pointer, "type"), ticked(feature.name) + " is a " + std::string(name(feature.type)) +
                                     ", not a " + std::string(name(node.type)));
    }
  }

  void check_predicate_node(const std::string& pointer, const Node& node,
                            const ExprContext& context) {
    if (node.index < 0 || node.index >= context.predicates) {
      if (context.in_predicate) {
        error(at(pointer, "index"), "predicate index " + std::to_string(node.index) +
                                        " must refer to an earlier predicate (this is predicate " +
                                        std::to_string(context.predicates) + ")");
      } else {
        error(at(pointer, "index"), "predicate index " + std::to_string(node.index) +
                                        " out of range (" + std::to_string(context.predicates) +
                                        " predicates)");
      }
    }
    check_result(pointer, node, ValueType::Boolean);
  }

  const Playbook& playbook_;
  std::vector<IrError> errors_;
};

}  // namespace

std::vector<IrError> validate(const Playbook& playbook) { return Validator(playbook).run(); }

}  // namespace huddle::ir
