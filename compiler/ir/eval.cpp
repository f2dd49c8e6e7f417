#include "compiler/ir/eval.h"

#include <algorithm>
#include <cmath>

namespace huddle::ir {
namespace {

// Every node's value is a Point: a number, a boolean (0 or 1) and a possession (its
// PossessionValue) use x; a point uses both.
Point read_feature(Feature feature, const TeamFeatures& team, const RobotFeatures& robot) {
  switch (feature) {
    case Feature::Half:
      return {static_cast<double>(team.half), 0};
    case Feature::TimeLeft:
      return {team.time_left, 0};
    case Feature::HalfTimeLeft:
      return {team.half_time_left, 0};
    case Feature::OurScore:
      return {static_cast<double>(team.our_score), 0};
    case Feature::TheirScore:
      return {static_cast<double>(team.their_score), 0};
    case Feature::GoalDiff:
      return {static_cast<double>(team.our_score - team.their_score), 0};
    case Feature::OurActive:
      return {static_cast<double>(team.our_active), 0};
    case Feature::TheirActive:
      return {static_cast<double>(team.their_active), 0};
    case Feature::Possession:
      return {static_cast<double>(team.possession), 0};
    case Feature::BallX:
      return {team.ball.x, 0};
    case Feature::BallY:
      return {team.ball.y, 0};
    case Feature::FieldLength:
      return {team.field_length, 0};
    case Feature::FieldWidth:
      return {team.field_width, 0};
    case Feature::Ball:
      return team.ball;
    case Feature::OurGoal:
      return {-team.field_length / 2, 0};
    case Feature::TheirGoal:
      return {team.field_length / 2, 0};
    case Feature::SelfX:
      return {robot.position.x, 0};
    case Feature::SelfY:
      return {robot.position.y, 0};
    case Feature::SelfNumber:
      return {static_cast<double>(robot.number), 0};
    case Feature::SelfHasBall:
      return {robot.has_ball ? 1.0 : 0.0, 0};
    case Feature::SelfHoldsRole:
      return {robot.holds_role ? 1.0 : 0.0, 0};
    case Feature::TimeToBall:
      return {robot.time_to_ball, 0};
    case Feature::Self:
      return robot.position;
  }
  return {};
}

bool compare(Op op, double a, double b) {
  switch (op) {
    case Op::Lt:
      return a < b;
    case Op::Le:
      return a <= b;
    case Op::Gt:
      return a > b;
    default:
      return a >= b;  // Op::Ge
  }
}

// ir.h's hysteretic comparison: while the last result was true, the threshold sits half a band
// on the far side, so that small moves back across `b` keep it true; while false, half a band on
// the near side. The first evaluation (state -1) is the plain comparison.
bool compare_with_band(Op op, double a, double b, double band, std::int8_t& state) {
  const double half = band / 2;
  bool result = false;
  if (state < 0) {
    result = compare(op, a, b);
  } else {
    const bool was = state != 0;
    switch (op) {
      case Op::Lt:
        result = was ? a < b + half : a < b - half;
        break;
      case Op::Le:
        result = was ? a <= b + half : a <= b - half;
        break;
      case Op::Gt:
        result = was ? a > b - half : a > b + half;
        break;
      default:
        result = was ? a >= b - half : a >= b + half;
        break;  // Op::Ge
    }
  }
  state = result ? 1 : 0;
  return result;
}

double truth(bool value) { return value ? 1.0 : 0.0; }

// One forward pass over a validated tape: every operand index is an earlier node, every slot is
// below the expression's state_slots, every type fits its op. The result is values[count - 1].
void run_tape(const Node* nodes, std::size_t count, const TeamFeatures& team,
              const RobotFeatures& robot, const std::uint8_t* predicate_values, std::int8_t* slots,
              Point* values) {
  for (std::size_t k = 0; k < count; ++k) {
    const Node& node = nodes[k];
    // Operand values; only those the op has are meaningful, the others are never read.
    const Point a = node.a >= 0 ? values[node.a] : Point{};
    const Point b = node.b >= 0 ? values[node.b] : Point{};
    Point& out = values[k];
    out = Point{};
    switch (node.op) {
      case Op::Constant:
        out.x = node.constant;
        break;
      case Op::Feature:
        out = read_feature(node.feature, team, robot);
        break;
      case Op::Predicate:
        out.x = predicate_values != nullptr ? truth(predicate_values[node.index] != 0) : 0.0;
        break;
      case Op::Not:
        out.x = truth(a.x == 0);
        break;
      case Op::Neg:
        out.x = -a.x;
        break;
      case Op::And:
        out.x = truth(a.x != 0 && b.x != 0);
        break;
      case Op::Or:
        out.x = truth(a.x != 0 || b.x != 0);
        break;
      case Op::Add:
        out.x = a.x + b.x;
        break;
      case Op::Sub:
        out.x = a.x - b.x;
        break;
      case Op::Mul:
        out.x = a.x * b.x;
        break;
      case Op::Div:
        out.x = b.x == 0 ? 0.0 : a.x / b.x;
        break;
      case Op::Lt:
      case Op::Le:
      case Op::Gt:
      case Op::Ge:
        out.x =
            truth(node.band > 0 ? compare_with_band(node.op, a.x, b.x, node.band, slots[node.slot])
                                : compare(node.op, a.x, b.x));
        break;
      case Op::Eq:
        out.x = truth(a.x == b.x);
        break;
      case Op::Ne:
        out.x = truth(a.x != b.x);
        break;
      case Op::Abs:
        out.x = std::fabs(a.x);
        break;
      case Op::Min:
        out.x = b.x < a.x ? b.x : a.x;
        break;
      case Op::Max:
        out.x = a.x < b.x ? b.x : a.x;
        break;
      case Op::Clamp: {
        const double low = b.x;
        const double high = values[node.c].x;
        // max, then min: with low > high the result is high (std::clamp would be undefined).
        const double raised = a.x < low ? low : a.x;
        out.x = high < raised ? high : raised;
        break;
      }
      case Op::If:
        out = a.x != 0 ? b : values[node.c];
        break;
      case Op::MakePoint:
        out = Point{a.x, b.x};
        break;
      case Op::Distance: {
        const double dx = a.x - b.x;
        const double dy = a.y - b.y;
        out.x = std::sqrt(dx * dx + dy * dy);  // sqrt is correctly rounded: the same everywhere
        break;
      }
    }
  }
}

std::size_t largest_expression(const Playbook& playbook) {
  std::size_t largest = 1;
  for (const Predicate& predicate : playbook.predicates) {
    largest = std::max(largest, predicate.expr.nodes.size());
  }
  for (const Role& role : playbook.roles) largest = std::max(largest, role.utility.nodes.size());
  return largest;
}

const RobotFeatures kNoRobot{};

}  // namespace

EvalScratch::EvalScratch(const Playbook& playbook) : values_(largest_expression(playbook)) {}

Point* EvalScratch::values(std::size_t nodes) {
  if (values_.size() < nodes) values_.resize(nodes);
  return values_.data();
}

double evaluate_number(const Expr& expr, const TeamFeatures& team, const RobotFeatures* robot,
                       const PredicateEvaluator* predicates, EvalScratch& scratch) {
  const std::size_t count = expr.nodes.size();
  if (count == 0) return 0;  // not in a valid IR; cheaper to answer than to explain
  Point* values = scratch.values(count);
  run_tape(expr.nodes.data(), count, team, robot != nullptr ? *robot : kNoRobot,
           predicates != nullptr ? predicates->values_.data() : nullptr, nullptr, values);
  return values[count - 1].x;
}

PredicateEvaluator::PredicateEvaluator(const Playbook& playbook) : scratch_(playbook) {
  const std::size_t count = playbook.predicates.size();
  node_begin_.reserve(count + 1);
  slot_begin_.reserve(count + 1);
  hold_.reserve(count);
  std::size_t slot_count = 0;
  for (const Predicate& predicate : playbook.predicates) {
    node_begin_.push_back(static_cast<std::uint32_t>(nodes_.size()));
    slot_begin_.push_back(static_cast<std::uint32_t>(slot_count));
    nodes_.insert(nodes_.end(), predicate.expr.nodes.begin(), predicate.expr.nodes.end());
    slot_count += static_cast<std::size_t>(predicate.expr.state_slots);
    hold_.push_back(predicate.hold);
  }
  node_begin_.push_back(static_cast<std::uint32_t>(nodes_.size()));
  slot_begin_.push_back(static_cast<std::uint32_t>(slot_count));
  slots_.assign(slot_count, -1);
  values_.assign(count, 0);
  raw_.assign(count, 0);
  pending_.assign(count, 0);
  pending_since_.assign(count, 0.0);
}

void PredicateEvaluator::update(const TeamFeatures& team, double now_seconds) {
  const std::size_t count = values_.size();
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t begin = node_begin_[i];
    const std::size_t size = node_begin_[i + 1] - begin;
    Point* values = scratch_.values(size);
    run_tape(nodes_.data() + begin, size, team, kNoRobot, values_.data(),
             slots_.data() + slot_begin_[i], values);
    const std::uint8_t raw = values[size - 1].x != 0 ? 1 : 0;
    raw_[i] = raw;
    if (!started_ || raw == values_[i]) {
      values_[i] = raw;
      pending_[i] = 0;
      continue;
    }
    if (pending_[i] == 0) {
      pending_[i] = 1;
      pending_since_[i] = now_seconds;
    }
    if (now_seconds - pending_since_[i] >= hold_[i]) {
      values_[i] = raw;
      pending_[i] = 0;
    }
  }
  started_ = true;
}

bool PredicateEvaluator::applicable(const Play& play) const {
  if (play.applicable.empty()) return true;
  for (const std::vector<Literal>& conjunction : play.applicable) {
    bool all = true;
    for (const Literal& literal : conjunction) {
      if (value(literal.predicate) == literal.negated) {
        all = false;
        break;
      }
    }
    if (all) return true;
  }
  return false;
}

double PredicateEvaluator::utility(const Role& role, const TeamFeatures& team,
                                   const RobotFeatures& robot) {
  return evaluate_number(role.utility, team, &robot, this, scratch_);
}

void PredicateEvaluator::reset() {
  std::fill(slots_.begin(), slots_.end(), std::int8_t{-1});
  std::fill(values_.begin(), values_.end(), std::uint8_t{0});
  std::fill(raw_.begin(), raw_.end(), std::uint8_t{0});
  std::fill(pending_.begin(), pending_.end(), std::uint8_t{0});
  std::fill(pending_since_.begin(), pending_since_.end(), 0.0);
  started_ = false;
}

}  // namespace huddle::ir
