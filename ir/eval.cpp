#include "ir/eval.h"

#include <algorithm>
#include <bit>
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
// Each op reads only the operands it has (a validated tape gives those), so no operand is
// fetched or tested for absence unless it is used.
void run_tape(const Node* nodes, std::size_t count, const TeamFeatures& team,
              const RobotFeatures& robot, const std::uint8_t* predicate_values, std::int8_t* slots,
              Point* values) {
  for (std::size_t k = 0; k < count; ++k) {
    const Node& node = nodes[k];
    Point& out = values[k];
    switch (node.op) {
      case Op::Constant:
        out = Point{node.constant, 0};
        break;
      case Op::Feature:
        out = read_feature(node.feature, team, robot);
        break;
      case Op::Predicate:
        out =
            Point{predicate_values != nullptr ? truth(predicate_values[node.index] != 0) : 0.0, 0};
        break;
      case Op::Not:
        out = Point{truth(values[node.a].x == 0), 0};
        break;
      case Op::Neg:
        out = Point{-values[node.a].x, 0};
        break;
      case Op::And:
        out = Point{truth(values[node.a].x != 0 && values[node.b].x != 0), 0};
        break;
      case Op::Or:
        out = Point{truth(values[node.a].x != 0 || values[node.b].x != 0), 0};
        break;
      case Op::Add:
        out = Point{values[node.a].x + values[node.b].x, 0};
        break;
      case Op::Sub:
        out = Point{values[node.a].x - values[node.b].x, 0};
        break;
      case Op::Mul:
        out = Point{values[node.a].x * values[node.b].x, 0};
        break;
      case Op::Div: {
        const double b = values[node.b].x;
        out = Point{b == 0 ? 0.0 : values[node.a].x / b, 0};
        break;
      }
      case Op::Lt:
      case Op::Le:
      case Op::Gt:
      case Op::Ge: {
        const double a = values[node.a].x;
        const double b = values[node.b].x;
        out = Point{
            truth(node.band > 0 ? compare_with_band(node.op, a, b, node.band, slots[node.slot])
                                : compare(node.op, a, b)),
            0};
        break;
      }
      case Op::Eq:
        out = Point{truth(values[node.a].x == values[node.b].x), 0};
        break;
      case Op::Ne:
        out = Point{truth(values[node.a].x != values[node.b].x), 0};
        break;
      case Op::Abs:
        out = Point{std::fabs(values[node.a].x), 0};
        break;
      case Op::Min: {
        const double a = values[node.a].x;
        const double b = values[node.b].x;
        out = Point{b < a ? b : a, 0};
        break;
      }
      case Op::Max: {
        const double a = values[node.a].x;
        const double b = values[node.b].x;
        out = Point{a < b ? b : a, 0};
        break;
      }
      case Op::Clamp: {
        const double a = values[node.a].x;
        const double low = values[node.b].x;
        const double high = values[node.c].x;
        // max, then min: with low > high the result is high (std::clamp would be undefined).
        const double raised = a < low ? low : a;
        out = Point{high < raised ? high : raised, 0};
        break;
      }
      case Op::If:
        out = values[node.a].x != 0 ? values[node.b] : values[node.c];
        break;
      case Op::MakePoint:
        out = Point{values[node.a].x, values[node.b].x};
        break;
      case Op::Distance: {
        const Point& a = values[node.a];
        const Point& b = values[node.b];
        const double dx = a.x - b.x;
        const double dy = a.y - b.y;
        // sqrt is correctly rounded: the same everywhere.
        out = Point{std::sqrt(dx * dx + dy * dy), 0};
        break;
      }
    }
  }
}

// The TeamFeatures fields a feature reads, as bits (kTeam*); robot features read none.
enum : std::uint32_t {
  kHalf = 1U << 0,
  kTimeLeft = 1U << 1,
  kHalfTimeLeft = 1U << 2,
  kOurScore = 1U << 3,
  kTheirScore = 1U << 4,
  kOurActive = 1U << 5,
  kTheirActive = 1U << 6,
  kPossession = 1U << 7,
  kBallX = 1U << 8,
  kBallY = 1U << 9,
  kFieldLength = 1U << 10,
  kFieldWidth = 1U << 11,
};

std::uint32_t team_fields_read(Feature feature) {
  switch (feature) {
    case Feature::Half:
      return kHalf;
    case Feature::TimeLeft:
      return kTimeLeft;
    case Feature::HalfTimeLeft:
      return kHalfTimeLeft;
    case Feature::OurScore:
      return kOurScore;
    case Feature::TheirScore:
      return kTheirScore;
    case Feature::GoalDiff:
      return kOurScore | kTheirScore;
    case Feature::OurActive:
      return kOurActive;
    case Feature::TheirActive:
      return kTheirActive;
    case Feature::Possession:
      return kPossession;
    case Feature::BallX:
      return kBallX;
    case Feature::BallY:
      return kBallY;
    case Feature::FieldLength:
      return kFieldLength;
    case Feature::FieldWidth:
      return kFieldWidth;
    case Feature::Ball:
      return kBallX | kBallY;
    case Feature::OurGoal:
    case Feature::TheirGoal:
      return kFieldLength;
    case Feature::SelfX:
    case Feature::SelfY:
    case Feature::SelfNumber:
    case Feature::SelfHasBall:
    case Feature::SelfHoldsRole:
    case Feature::TimeToBall:
    case Feature::Self:
      return 0;
  }
  return ~0U;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// The fields that differ between two feature sets (bit for bit: an unchanged NaN is unchanged).
std::uint32_t changed_fields(const TeamFeatures& now, const TeamFeatures& last) {
  std::uint32_t changed = 0;
  if (now.half != last.half) changed |= kHalf;
  if (!same_bits(now.time_left, last.time_left)) changed |= kTimeLeft;
  if (!same_bits(now.half_time_left, last.half_time_left)) changed |= kHalfTimeLeft;
  if (now.our_score != last.our_score) changed |= kOurScore;
  if (now.their_score != last.their_score) changed |= kTheirScore;
  if (now.our_active != last.our_active) changed |= kOurActive;
  if (now.their_active != last.their_active) changed |= kTheirActive;
  if (now.possession != last.possession) changed |= kPossession;
  if (!same_bits(now.ball.x, last.ball.x)) changed |= kBallX;
  if (!same_bits(now.ball.y, last.ball.y)) changed |= kBallY;
  if (!same_bits(now.field_length, last.field_length)) changed |= kFieldLength;
  if (!same_bits(now.field_width, last.field_width)) changed |= kFieldWidth;
  return changed;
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
    std::uint32_t fields = 0;
    read_begin_.push_back(static_cast<std::uint32_t>(reads_.size()));
    for (const Node& node : predicate.expr.nodes) {
      if (node.op == Op::Feature) fields |= team_fields_read(node.feature);
      if (node.op == Op::Predicate) reads_.push_back(static_cast<std::uint32_t>(node.index));
    }
    fields_read_.push_back(fields);
  }
  node_begin_.push_back(static_cast<std::uint32_t>(nodes_.size()));
  slot_begin_.push_back(static_cast<std::uint32_t>(slot_count));
  read_begin_.push_back(static_cast<std::uint32_t>(reads_.size()));
  changed_.assign(count, 0);
  slots_.assign(slot_count, -1);
  values_.assign(count, 0);
  raw_.assign(count, 0);
  pending_.assign(count, 0);
  pending_since_.assign(count, 0.0);
}

void PredicateEvaluator::update(const TeamFeatures& team, double now_seconds) {
  const std::size_t count = values_.size();
  // A predicate's raw value is a function of the team fields it reads, the values of the
  // predicates it reads and its hysteresis slots. A hysteretic comparison given the inputs of its
  // last evaluation returns that evaluation's result (once true, a < b + band/2 holds where
  // a < b - band/2 or a < b did; once false likewise), so with none of those inputs changed since
  // the last update the raw value is the last one and its tape need not run. HOLD still runs.
  const std::uint32_t changed = started_ ? changed_fields(team, last_team_) : ~0U;
  last_team_ = team;
  // Raw pointers, loaded once: the byte-sized stores below may alias anything, and would make
  // the compiler reload every vector's data pointer after each of them.
  const std::uint32_t* const fields_read = fields_read_.data();
  const std::uint32_t* const reads = reads_.data();
  const std::uint32_t* const read_begin = read_begin_.data();
  const std::uint32_t* const node_begin = node_begin_.data();
  const std::uint32_t* const slot_begin = slot_begin_.data();
  const double* const hold = hold_.data();
  const Node* const nodes = nodes_.data();
  std::int8_t* const slots = slots_.data();
  std::uint8_t* const values = values_.data();
  std::uint8_t* const raws = raw_.data();
  std::uint8_t* const pending = pending_.data();
  std::uint8_t* const changes = changed_.data();
  double* const pending_since = pending_since_.data();
  const bool started = started_;
  for (std::size_t i = 0; i < count; ++i) {
    bool stale = !started || (fields_read[i] & changed) != 0;
    for (std::size_t r = read_begin[i]; !stale && r < read_begin[i + 1]; ++r) {
      stale = changes[reads[r]] != 0;
    }
    std::uint8_t raw = raws[i];
    if (stale) {
      const std::size_t begin = node_begin[i];
      const std::size_t size = node_begin[i + 1] - begin;
      Point* tape = scratch_.values(size);
      run_tape(nodes + begin, size, team, kNoRobot, values, slots + slot_begin[i], tape);
      raw = tape[size - 1].x != 0 ? 1 : 0;
      raws[i] = raw;
    }
    const std::uint8_t before = values[i];
    if (!started || raw == before) {
      values[i] = raw;
      pending[i] = 0;
    } else {
      if (pending[i] == 0) {
        pending[i] = 1;
        pending_since[i] = now_seconds;
      }
      if (now_seconds - pending_since[i] >= hold[i]) {
        values[i] = raw;
        pending[i] = 0;
      }
    }
    changes[i] = values[i] != before ? 1 : 0;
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
  std::fill(changed_.begin(), changed_.end(), std::uint8_t{0});
  started_ = false;
}

}  // namespace huddle::ir
