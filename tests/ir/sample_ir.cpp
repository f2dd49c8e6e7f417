#include "tests/ir/sample_ir.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ir/features.h"

namespace huddle::ir::testing {

std::int32_t Tape::push(Node node) {
  expr_.nodes.push_back(node);
  return static_cast<std::int32_t>(expr_.nodes.size() - 1);
}

std::int32_t Tape::number(double value) {
  return push(Node{.op = Op::Constant, .type = ValueType::Number, .constant = value});
}

std::int32_t Tape::boolean(bool value) {
  return push(Node{.op = Op::Constant, .type = ValueType::Boolean, .constant = value ? 1.0 : 0.0});
}

std::int32_t Tape::possession(PossessionValue value) {
  return push(Node{
      .op = Op::Constant, .type = ValueType::Possession, .constant = static_cast<double>(value)});
}

std::int32_t Tape::feature(Feature feature) {
  return push(Node{.op = Op::Feature, .type = info(feature).type, .feature = feature});
}

std::int32_t Tape::predicate(std::int32_t index) {
  return push(Node{.op = Op::Predicate, .type = ValueType::Boolean, .index = index});
}

std::int32_t Tape::op(Op op, std::int32_t a, std::int32_t b, std::int32_t c) {
  ValueType type = ValueType::Number;
  switch (op) {
    case Op::Not:
    case Op::And:
    case Op::Or:
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne:
      type = ValueType::Boolean;
      break;
    case Op::MakePoint:
      type = ValueType::Point;
      break;
    case Op::If:
      type = expr_.nodes.at(static_cast<std::size_t>(b)).type;
      break;
    default:
      break;
  }
  return push(Node{.op = op, .type = type, .a = a, .b = b, .c = c});
}

std::int32_t Tape::compare(Op op, std::int32_t a, std::int32_t b, double band) {
  Node node{.op = op, .type = ValueType::Boolean, .a = a, .b = b};
  if (band > 0) {
    node.band = band;
    node.slot = expr_.state_slots++;
  }
  return push(node);
}

Expr Tape::done() const {
  Expr expr = expr_;
  expr.type = expr.nodes.back().type;
  return expr;
}

namespace {

Predicate make_predicate(std::string name, const Tape& tape, double hysteresis = 0,
                         double hold = 0) {
  return Predicate{std::move(name), tape.done(), hysteresis, hold};
}

Role make_role(std::string name, Behavior behavior, Region region, const Tape& tape) {
  return Role{std::move(name), behavior, region, tape.done()};
}

}  // namespace

Playbook sample_playbook(Scheme scheme) {
  Playbook playbook;
  playbook.source = "sample.play";
  playbook.team_size = 4;
  playbook.scheme = scheme;
  playbook.comm_timeout = 1.5;
  playbook.fixed_leader = 3;
  playbook.greedy_hysteresis = 0.25;

  // Every node is built in a statement of its own: the order in which a function's arguments
  // are evaluated is unspecified, and the tape (and so the golden file) must not depend on it.
  // 0 fewerPlayers = ourActive < theirActive
  {
    Tape t;
    const auto ours = t.feature(Feature::OurActive);
    const auto theirs = t.feature(Feature::TheirActive);
    t.compare(Op::Lt, ours, theirs);
    playbook.predicates.push_back(make_predicate("fewerPlayers", t));
  }
  // 1 secondHalf = half == 2
  {
    Tape t;
    const auto half = t.feature(Feature::Half);
    const auto two = t.number(2);
    t.op(Op::Eq, half, two);
    playbook.predicates.push_back(make_predicate("secondHalf", t));
  }
  // 2 winningBy2OrMoreGoals = goalDiff >= 2
  {
    Tape t;
    const auto diff = t.feature(Feature::GoalDiff);
    const auto two = t.number(2);
    t.compare(Op::Ge, diff, two);
    playbook.predicates.push_back(make_predicate("winningBy2OrMoreGoals", t));
  }
  // 3 possessionOurs = possession == ours HOLD 0.5
  {
    Tape t;
    const auto possession = t.feature(Feature::Possession);
    const auto ours = t.possession(PossessionValue::Ours);
    t.op(Op::Eq, possession, ours);
    playbook.predicates.push_back(make_predicate("possessionOurs", t, 0, 0.5));
  }
  // 4 ballInOurHalf = ball.x < 0 HYSTERESIS 0.2
  {
    Tape t;
    const auto x = t.feature(Feature::BallX);
    const auto zero = t.number(0);
    t.compare(Op::Lt, x, zero, 0.2);
    playbook.predicates.push_back(make_predicate("ballInOurHalf", t, 0.2));
  }
  // 5 late = timeLeft <= 120 and not halfTimeLeft > 500 or ourScore != theirScore HOLD 1.5
  {
    Tape t;
    const auto time_left = t.feature(Feature::TimeLeft);
    const auto two_minutes = t.number(120);
    const auto soon = t.compare(Op::Le, time_left, two_minutes);
    const auto half_left = t.feature(Feature::HalfTimeLeft);
    const auto limit = t.number(500);
    const auto long_half = t.compare(Op::Gt, half_left, limit);
    const auto short_half = t.op(Op::Not, long_half);
    const auto both = t.op(Op::And, soon, short_half);
    const auto ours = t.feature(Feature::OurScore);
    const auto theirs = t.feature(Feature::TheirScore);
    const auto unequal = t.op(Op::Ne, ours, theirs);
    t.op(Op::Or, both, unequal);
    playbook.predicates.push_back(make_predicate("late", t, 0, 1.5));
  }
  // 6 ballWideInOurHalf = ballInOurHalf and abs(ball.y) > field.width / 4 HYSTERESIS 0.1
  //                       and ball.x >= -field.length / 3 HYSTERESIS 0.1
  {
    Tape t;
    const auto in_half = t.predicate(4);
    const auto y = t.feature(Feature::BallY);
    const auto abs_y = t.op(Op::Abs, y);
    const auto width = t.feature(Feature::FieldWidth);
    const auto four = t.number(4);
    const auto quarter = t.op(Op::Div, width, four);
    const auto wide = t.compare(Op::Gt, abs_y, quarter, 0.1);
    const auto x = t.feature(Feature::BallX);
    const auto length = t.feature(Feature::FieldLength);
    const auto minus_length = t.op(Op::Neg, length);
    const auto three = t.number(3);
    const auto third = t.op(Op::Div, minus_length, three);
    const auto deep = t.compare(Op::Ge, x, third, 0.1);
    const auto first = t.op(Op::And, in_half, wide);
    t.op(Op::And, first, deep);
    playbook.predicates.push_back(make_predicate("ballWideInOurHalf", t, 0.1));
  }
  // 7 ballNearOurGoal = distance(ball, ourGoal) < 1.5 HYSTERESIS 0.2 or false
  {
    Tape t;
    const auto ball = t.feature(Feature::Ball);
    const auto goal = t.feature(Feature::OurGoal);
    const auto distance = t.op(Op::Distance, ball, goal);
    const auto limit = t.number(1.5);
    const auto near = t.compare(Op::Lt, distance, limit, 0.2);
    const auto no = t.boolean(false);
    t.op(Op::Or, near, no);
    playbook.predicates.push_back(make_predicate("ballNearOurGoal", t, 0.2));
  }

  // Roles, one per behavior; their utilities use every robot feature.
  {
    Tape t;  // -distance(self, ourGoal)
    const auto self = t.feature(Feature::Self);
    const auto goal = t.feature(Feature::OurGoal);
    const auto distance = t.op(Op::Distance, self, goal);
    t.op(Op::Neg, distance);
    playbook.roles.push_back(make_role("Goalkeeper", Behavior::KeepGoal, {-1, -0.5, -0.7, 0.5}, t));
  }
  {
    Tape t;  // -distance(self, point(-field.length / 2, 0))
    const auto self = t.feature(Feature::Self);
    const auto length = t.feature(Feature::FieldLength);
    const auto minus_length = t.op(Op::Neg, length);
    const auto two = t.number(2);
    const auto goal_x = t.op(Op::Div, minus_length, two);
    const auto zero = t.number(0);
    const auto goal = t.op(Op::MakePoint, goal_x, zero);
    const auto distance = t.op(Op::Distance, self, goal);
    t.op(Op::Neg, distance);
    playbook.roles.push_back(make_role("Defender", Behavior::Defend, {-1, -1, 0.1, 1}, t));
  }
  {
    Tape t;  // clamp(-self.x, -1, 1)
    const auto x = t.feature(Feature::SelfX);
    const auto minus_x = t.op(Op::Neg, x);
    const auto low = t.number(-1);
    const auto high = t.number(1);
    t.op(Op::Clamp, minus_x, low, high);
    playbook.roles.push_back(make_role("Guard", Behavior::Guard, {-1, -0.7, -0.45, 0.7}, t));
  }
  {
    Tape t;  // -distance(self, ball)
    const auto self = t.feature(Feature::Self);
    const auto ball = t.feature(Feature::Ball);
    const auto distance = t.op(Op::Distance, self, ball);
    t.op(Op::Neg, distance);
    playbook.roles.push_back(make_role("Supporter", Behavior::Support, {-0.7, -1, 0.8, 1}, t));
  }
  {
    Tape t;  // -timeToBall
    const auto time = t.feature(Feature::TimeToBall);
    t.op(Op::Neg, time);
    playbook.roles.push_back(make_role("Independent", Behavior::Roam, {-1, -1, 1, 1}, t));
  }
  {
    Tape t;  // self.x - abs(self.y)
    const auto x = t.feature(Feature::SelfX);
    const auto y = t.feature(Feature::SelfY);
    const auto abs_y = t.op(Op::Abs, y);
    t.op(Op::Sub, x, abs_y);
    playbook.roles.push_back(make_role("Striker", Behavior::Attack, {-0.2, -1, 1, 1}, t));
  }
  {
    Tape t;  // max(min(-timeToBall, 5), -10) * 1
    const auto time = t.feature(Feature::TimeToBall);
    const auto minus_time = t.op(Op::Neg, time);
    const auto five = t.number(5);
    const auto capped = t.op(Op::Min, minus_time, five);
    const auto floor = t.number(-10);
    const auto floored = t.op(Op::Max, capped, floor);
    const auto one = t.number(1);
    t.op(Op::Mul, floored, one);
    playbook.roles.push_back(make_role("InterceptBall", Behavior::Intercept, {-1, -1, 1, 1}, t));
  }
  {
    Tape t;  // -timeToBall + if(self.hasBall, 10, 0) + if(self.holdsRole, 0.5, 0)
    const auto time = t.feature(Feature::TimeToBall);
    const auto base = t.op(Op::Neg, time);
    const auto has_ball = t.feature(Feature::SelfHasBall);
    const auto ten = t.number(10);
    const auto zero = t.number(0);
    const auto ball_bonus = t.op(Op::If, has_ball, ten, zero);
    const auto sum = t.op(Op::Add, base, ball_bonus);
    const auto holds = t.feature(Feature::SelfHoldsRole);
    const auto half = t.number(0.5);
    const auto role_bonus = t.op(Op::If, holds, half, zero);
    t.op(Op::Add, sum, role_bonus);
    playbook.roles.push_back(make_role("AttackWithBall", Behavior::Dribble, {-1, -1, 1, 1}, t));
  }
  {
    Tape t;  // -distance(self, if(possessionOurs, theirGoal, ourGoal)) / self.number
    const auto ours = t.predicate(3);
    const auto their_goal = t.feature(Feature::TheirGoal);
    const auto our_goal = t.feature(Feature::OurGoal);
    const auto target = t.op(Op::If, ours, their_goal, our_goal);
    const auto self = t.feature(Feature::Self);
    const auto away = t.op(Op::Distance, self, target);
    const auto minus_away = t.op(Op::Neg, away);
    const auto number = t.feature(Feature::SelfNumber);
    t.op(Op::Div, minus_away, number);
    playbook.roles.push_back(make_role("AttackWithoutBall", Behavior::Advance, {0, -1, 1, 1}, t));
  }

  // FIXED 1 Goalkeeper: three robots are assigned.
  playbook.fixed.push_back(Fixed{1, 0});

  Play defense;
  defense.name = "StrongDefense";
  defense.weight = 3;
  defense.applicable = {{Literal{0, false}}, {Literal{1, false}, Literal{2, false}}};
  defense.form = RoleForm::Roles;
  defense.roles_for_count = {{1}, {1, 2}, {1, 2, 4}};
  playbook.plays.push_back(defense);

  Play attack;
  attack.name = "Attack";
  attack.weight = 2.5;
  attack.applicable = {{Literal{3, false}, Literal{4, true}}};
  attack.form = RoleForm::Order;
  attack.order = {7, 8, 3, 6};
  attack.roles_for_count = {{7}, {7, 8}, {7, 8, 3}};
  attack.duration = 12.5;
  playbook.plays.push_back(attack);

  Play balanced;
  balanced.name = "Balanced";
  balanced.weight = 0;
  balanced.form = RoleForm::Roles;
  balanced.roles_for_count = {{4}, {1, 4}, {1, 5, 4}};
  playbook.plays.push_back(balanced);

  playbook.default_play = 2;
  playbook.forbidden.push_back(Forbid{0, 1});

  // Weighted selection (the play-based scheme's only) with every kind of outcome; adaptation is
  // off, so that any weight stays valid (the loader's tests turn it on).
  if (scheme == Scheme::PlayBased) playbook.selection = Selection::Weighted;
  Adaptation& adaptation = playbook.adaptation;
  adaptation.rule = UpdateRule::Exp3;
  adaptation.rate = 0.25;
  adaptation.min_weight = 0.5;
  adaptation.max_weight = 8;
  adaptation.outcomes = {
      {OutcomeKind::GoalFor, -1, 1},           {OutcomeKind::GoalAgainst, -1, -1},
      {OutcomeKind::TheirHalf, -1, 0.3},       {OutcomeKind::PossessionWon, -1, 0.2},
      {OutcomeKind::PossessionLost, -1, -0.2}, {OutcomeKind::Timeout, -1, -0.1},
      {OutcomeKind::Predicate, 7, 0.5},
  };
  return playbook;
}

std::string read_source_file(const std::string& relative_path) {
  std::ifstream file(std::string(HUDDLE_SOURCE_DIR) + "/" + relative_path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + relative_path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace huddle::ir::testing
