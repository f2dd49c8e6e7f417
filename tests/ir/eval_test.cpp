// This file replaces the global operator new/delete to count allocations. GCC 12 at -O2 inlines
// the replacements into library code and takes the malloc/free pair behind them for a
// mismatched new/delete; they are a matched pair by construction.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include "ir/eval.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "ir/validate.h"
#include "tests/ir/sample_ir.h"

// Counts every allocation of the test program, so that a test can show that the evaluator makes
// none in steady state.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t /*size*/) noexcept { std::free(memory); }

namespace huddle::ir {
namespace {

using testing::sample_playbook;
using testing::Tape;

// A valid one-robot playbook around the given predicates (and one role whose utility reads
// predicate 0 when there is one).
Playbook playbook_with(std::vector<Predicate> predicates) {
  Playbook playbook;
  playbook.source = "eval_test.play";
  playbook.team_size = 1;
  playbook.predicates = std::move(predicates);
  for (std::size_t i = 0; i < playbook.predicates.size(); ++i) {
    playbook.predicates[i].name = "p" + std::to_string(i);  // names must be unique
  }
  Tape utility;
  if (playbook.predicates.empty()) {
    utility.number(0);
  } else {
    const auto p = utility.predicate(0);
    const auto yes = utility.number(1);
    const auto no = utility.number(2);
    utility.op(Op::If, p, yes, no);
  }
  playbook.roles.push_back(Role{"Anyone", Behavior::Roam, {}, utility.done()});
  Play play;
  play.name = "Only";
  play.roles_for_count = {{0}};
  playbook.plays.push_back(play);
  for (const IrError& error : validate(playbook)) ADD_FAILURE() << error.to_string();
  return playbook;
}

double evaluate(const Tape& tape, const TeamFeatures& team = {},
                const RobotFeatures* robot = nullptr) {
  const Expr expr = tape.done();
  EvalScratch scratch;
  return evaluate_number(expr, team, robot, nullptr, scratch);
}

TEST(EvalTest, Arithmetic) {
  Tape t;  // (3 + 4) * 2 - 10 / 4
  const auto three = t.number(3);
  const auto four = t.number(4);
  const auto sum = t.op(Op::Add, three, four);
  const auto two = t.number(2);
  const auto product = t.op(Op::Mul, sum, two);
  const auto ten = t.number(10);
  const auto quotient = t.op(Op::Div, ten, four);
  t.op(Op::Sub, product, quotient);
  EXPECT_EQ(evaluate(t), 11.5);

  Tape n;  // abs(-(2.5))
  const auto value = n.number(2.5);
  const auto negated = n.op(Op::Neg, value);
  EXPECT_EQ(evaluate(n), -2.5);
  n.op(Op::Abs, negated);
  EXPECT_EQ(evaluate(n), 2.5);
}

double binary(Op op, double a, double b) {
  Tape t;
  const auto x = t.number(a);
  const auto y = t.number(b);
  if (op == Op::Lt || op == Op::Le || op == Op::Gt || op == Op::Ge) {
    t.compare(op, x, y);
  } else {
    t.op(op, x, y);
  }
  return evaluate(t);
}

TEST(EvalTest, MinAndMax) {
  EXPECT_EQ(binary(Op::Min, 3, -1), -1);
  EXPECT_EQ(binary(Op::Min, -1, 3), -1);
  EXPECT_EQ(binary(Op::Max, 3, -1), 3);
  EXPECT_EQ(binary(Op::Max, -1, 3), 3);
}

TEST(EvalTest, DivisionByZeroGivesZero) {
  EXPECT_EQ(binary(Op::Div, 5, 0), 0);
  EXPECT_EQ(binary(Op::Div, -5, 0), 0);
  EXPECT_EQ(binary(Op::Div, 0, 0), 0);
  EXPECT_EQ(binary(Op::Div, 5, -0.0), 0);
  EXPECT_EQ(binary(Op::Div, 5, 2), 2.5);
}

double clamp(double value, double low, double high) {
  Tape t;
  const auto a = t.number(value);
  const auto b = t.number(low);
  const auto c = t.number(high);
  t.op(Op::Clamp, a, b, c);
  return evaluate(t);
}

TEST(EvalTest, Clamp) {
  EXPECT_EQ(clamp(5, 0, 1), 1);
  EXPECT_EQ(clamp(-5, 0, 1), 0);
  EXPECT_EQ(clamp(0.5, 0, 1), 0.5);
  EXPECT_EQ(clamp(0.5, 2, 1), 1);  // low above high: high wins
}

struct ComparisonCase {
  Op op;
  double a;
  double b;
  bool expected;
};

TEST(EvalTest, Comparisons) {
  const ComparisonCase cases[] = {
      {Op::Lt, 1, 2, true},    {Op::Lt, 2, 2, false}, {Op::Lt, 3, 2, false}, {Op::Le, 1, 2, true},
      {Op::Le, 2, 2, true},    {Op::Le, 3, 2, false}, {Op::Gt, 1, 2, false}, {Op::Gt, 2, 2, false},
      {Op::Gt, 3, 2, true},    {Op::Ge, 1, 2, false}, {Op::Ge, 2, 2, true},  {Op::Ge, 3, 2, true},
      {Op::Eq, 2, 2, true},    {Op::Eq, 2, 3, false}, {Op::Ne, 2, 2, false}, {Op::Ne, 2, 3, true},
      {Op::Eq, -0.0, 0, true},
  };
  for (const ComparisonCase& c : cases) {
    EXPECT_EQ(binary(c.op, c.a, c.b), c.expected ? 1.0 : 0.0)
        << static_cast<int>(c.op) << " " << c.a << " " << c.b;
  }
}

TEST(EvalTest, BooleanLogic) {
  for (bool x : {false, true}) {
    for (bool y : {false, true}) {
      Tape t;
      const auto a = t.boolean(x);
      const auto b = t.boolean(y);
      const auto both = t.op(Op::And, a, b);
      const auto either = t.op(Op::Or, a, b);
      const auto not_a = t.op(Op::Not, a);
      // (a and b) + 2 (a or b) + 4 (not a), as a number
      const auto two = t.number(2);
      const auto four = t.number(4);
      const auto one = t.number(1);
      const auto zero = t.number(0);
      const auto v1 = t.op(Op::If, both, one, zero);
      const auto v2 = t.op(Op::If, either, two, zero);
      const auto v4 = t.op(Op::If, not_a, four, zero);
      const auto partial = t.op(Op::Add, v1, v2);
      t.op(Op::Add, partial, v4);
      EXPECT_EQ(evaluate(t), (x && y ? 1 : 0) + (x || y ? 2 : 0) + (!x ? 4 : 0)) << x << y;
    }
  }
}

TEST(EvalTest, EqualityOnBooleansAndPossessions) {
  TeamFeatures team;
  team.possession = PossessionValue::Theirs;
  RobotFeatures robot;
  robot.has_ball = true;
  for (PossessionValue constant :
       {PossessionValue::None, PossessionValue::Ours, PossessionValue::Theirs}) {
    Tape t;
    const auto possession = t.feature(Feature::Possession);
    const auto value = t.possession(constant);
    t.op(Op::Eq, possession, value);
    EXPECT_EQ(evaluate(t, team), constant == PossessionValue::Theirs ? 1 : 0);
  }
  Tape t;
  const auto has_ball = t.feature(Feature::SelfHasBall);
  const auto yes = t.boolean(true);
  t.op(Op::Ne, has_ball, yes);
  EXPECT_EQ(evaluate(t, team, &robot), 0);
}

TEST(EvalTest, DistanceAndPoints) {
  Tape t;  // distance(point(1, 1), point(4, 5))
  const auto one = t.number(1);
  const auto p = t.op(Op::MakePoint, one, one);
  const auto four = t.number(4);
  const auto five = t.number(5);
  const auto q = t.op(Op::MakePoint, four, five);
  t.op(Op::Distance, p, q);
  EXPECT_EQ(evaluate(t), 5);
}

TEST(EvalTest, IfSelectsWholeValues) {
  for (bool condition : {false, true}) {
    Tape t;  // distance(if(c, point(3, 4), point(0, 0)), point(0, 0))
    const auto c = t.boolean(condition);
    const auto three = t.number(3);
    const auto four = t.number(4);
    const auto far = t.op(Op::MakePoint, three, four);
    const auto zero = t.number(0);
    const auto origin = t.op(Op::MakePoint, zero, zero);
    const auto chosen = t.op(Op::If, c, far, origin);
    t.op(Op::Distance, chosen, origin);
    EXPECT_EQ(evaluate(t), condition ? 5 : 0);
  }
}

double feature_value(Feature feature, const TeamFeatures& team, const RobotFeatures& robot) {
  Tape t;
  const auto value = t.feature(feature);
  if (feature == Feature::Possession) {
    // possession as its PossessionValue: if(possession == ours, 1, if(== theirs, 2, 0))
    const auto ours = t.possession(PossessionValue::Ours);
    const auto theirs = t.possession(PossessionValue::Theirs);
    const auto is_ours = t.op(Op::Eq, value, ours);
    const auto is_theirs = t.op(Op::Eq, value, theirs);
    const auto one = t.number(1);
    const auto two = t.number(2);
    const auto zero = t.number(0);
    const auto inner = t.op(Op::If, is_theirs, two, zero);
    t.op(Op::If, is_ours, one, inner);
  }
  return evaluate(t, team, &robot);
}

// Where a point feature is: its distance to point(x, y) is 0.
double distance_to(Feature feature, double x, double y, const TeamFeatures& team,
                   const RobotFeatures& robot) {
  Tape t;
  const auto point = t.feature(feature);
  const auto px = t.number(x);
  const auto py = t.number(y);
  const auto target = t.op(Op::MakePoint, px, py);
  t.op(Op::Distance, point, target);
  return evaluate(t, team, &robot);
}

TEST(EvalTest, FeaturesReadTheirInputs) {
  TeamFeatures team;
  team.half = 2;
  team.time_left = 300;
  team.half_time_left = 120;
  team.our_score = 3;
  team.their_score = 1;
  team.our_active = 4;
  team.their_active = 3;
  team.possession = PossessionValue::Ours;
  team.ball = {1.5, -0.5};
  team.field_length = 9;
  team.field_width = 6;
  RobotFeatures robot;
  robot.position = {-2, 1};
  robot.number = 3;
  robot.has_ball = true;
  robot.holds_role = false;
  robot.time_to_ball = 2.25;

  EXPECT_EQ(feature_value(Feature::Half, team, robot), 2);
  EXPECT_EQ(feature_value(Feature::TimeLeft, team, robot), 300);
  EXPECT_EQ(feature_value(Feature::HalfTimeLeft, team, robot), 120);
  EXPECT_EQ(feature_value(Feature::OurScore, team, robot), 3);
  EXPECT_EQ(feature_value(Feature::TheirScore, team, robot), 1);
  EXPECT_EQ(feature_value(Feature::GoalDiff, team, robot), 2);
  EXPECT_EQ(feature_value(Feature::OurActive, team, robot), 4);
  EXPECT_EQ(feature_value(Feature::TheirActive, team, robot), 3);
  EXPECT_EQ(feature_value(Feature::Possession, team, robot), 1);
  EXPECT_EQ(feature_value(Feature::BallX, team, robot), 1.5);
  EXPECT_EQ(feature_value(Feature::BallY, team, robot), -0.5);
  EXPECT_EQ(feature_value(Feature::FieldLength, team, robot), 9);
  EXPECT_EQ(feature_value(Feature::FieldWidth, team, robot), 6);
  EXPECT_EQ(distance_to(Feature::Ball, 1.5, -0.5, team, robot), 0);
  EXPECT_EQ(distance_to(Feature::OurGoal, -4.5, 0, team, robot), 0);
  EXPECT_EQ(distance_to(Feature::TheirGoal, 4.5, 0, team, robot), 0);
  EXPECT_EQ(feature_value(Feature::SelfX, team, robot), -2);
  EXPECT_EQ(feature_value(Feature::SelfY, team, robot), 1);
  EXPECT_EQ(feature_value(Feature::SelfNumber, team, robot), 3);
  EXPECT_EQ(feature_value(Feature::SelfHasBall, team, robot), 1);
  EXPECT_EQ(feature_value(Feature::SelfHoldsRole, team, robot), 0);
  EXPECT_EQ(feature_value(Feature::TimeToBall, team, robot), 2.25);
  EXPECT_EQ(distance_to(Feature::Self, -2, 1, team, robot), 0);
}

TEST(EvalTest, WithoutARobotRobotFeaturesReadDefaults) {
  Tape t;
  t.feature(Feature::SelfNumber);
  EXPECT_EQ(evaluate(t), 1);
}

Predicate predicate(std::string name, const Tape& tape, double hold = 0) {
  return Predicate{std::move(name), tape.done(), 0, hold};
}

// ball.x OP threshold, with a band (0 for none).
Predicate ball_x(Op op, double threshold, double band = 0, double hold = 0) {
  Tape t;
  const auto x = t.feature(Feature::BallX);
  const auto limit = t.number(threshold);
  t.compare(op, x, limit, band);
  return Predicate{"ballX", t.done(), band, hold};
}

// Predicate `index` (already declared) or its negation.
Predicate reference(std::string name, std::int32_t index, bool negate) {
  Tape t;
  const auto p = t.predicate(index);
  if (negate) t.op(Op::Not, p);
  return predicate(std::move(name), t);
}

TeamFeatures ball_at(double x) {
  TeamFeatures team;
  team.ball = {x, 0};
  return team;
}

TEST(PredicateEvaluatorTest, PredicatesReadEarlierPredicatesOfTheSameUpdate) {
  const Playbook playbook = playbook_with(
      {ball_x(Op::Gt, 0), reference("notAhead", 0, true), reference("same", 1, false)});
  PredicateEvaluator predicates(playbook);
  EXPECT_EQ(predicates.predicate_count(), 3u);
  predicates.update(ball_at(1), 0);
  EXPECT_TRUE(predicates.value(0));
  EXPECT_FALSE(predicates.value(1));
  EXPECT_FALSE(predicates.value(2));
  predicates.update(ball_at(-1), 0.01);
  EXPECT_FALSE(predicates.value(0));
  EXPECT_TRUE(predicates.value(1));
  EXPECT_TRUE(predicates.value(2));
}

TEST(PredicateEvaluatorTest, ReferencesSeeTheHeldValue) {
  const Playbook playbook =
      playbook_with({ball_x(Op::Gt, 0, 0, /*hold=*/1.0), reference("ahead", 0, false)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(-1), 0);
  EXPECT_FALSE(predicates.value(1));
  predicates.update(ball_at(1), 0.5);
  EXPECT_TRUE(predicates.raw_value(0));
  EXPECT_FALSE(predicates.value(0));
  EXPECT_FALSE(predicates.value(1));
  predicates.update(ball_at(1), 1.5);
  EXPECT_TRUE(predicates.value(0));
  EXPECT_TRUE(predicates.value(1));  // in the same update
}

// update() does not re-run a predicate whose inputs are those of the last update: the values
// must be those of running it, a banded comparison's memory and the references included.
TEST(PredicateEvaluatorTest, RepeatedFeaturesGiveTheSameValues) {
  const Playbook playbook =
      playbook_with({ball_x(Op::Gt, 0, /*band=*/0.2), reference("behind", 0, true)});
  PredicateEvaluator predicates(playbook);
  double now = 0;
  const std::pair<double, bool> steps[] = {{0.05, true},   // first: the plain comparison
                                           {-0.05, true},  // inside the band: stays
                                           {-0.15, false},
                                           {0.05, false},
                                           {0.15, true}};
  for (const auto& [x, expected] : steps) {
    for (int repeat = 0; repeat < 3; ++repeat) {
      predicates.update(ball_at(x), now += 0.01);
      EXPECT_EQ(predicates.value(0), expected) << "x " << x << ", repeat " << repeat;
      EXPECT_EQ(predicates.value(1), !expected) << "x " << x << ", repeat " << repeat;
    }
  }
}

TEST(PredicateEvaluatorTest, ValuesAreFalseBeforeTheFirstUpdate) {
  const Playbook playbook = playbook_with({ball_x(Op::Lt, 10)});
  const PredicateEvaluator predicates(playbook);
  EXPECT_FALSE(predicates.value(0));
}

// Each comparison with a band of 0.2 around 0: `true_side` is the sign of the ball's x for which
// the comparison is true.
struct BandCase {
  Op op;
  double true_side;
};

class HysteresisTest : public ::testing::TestWithParam<BandCase> {};

TEST_P(HysteresisTest, OscillationInsideTheBandDoesNotFlip) {
  const auto [op, side] = GetParam();
  const Playbook playbook = playbook_with({ball_x(op, 0, 0.2)});
  PredicateEvaluator predicates(playbook);
  double now = 0;
  auto at = [&](double x) {
    predicates.update(ball_at(side * x), now += 0.01);
    return predicates.value(0);
  };
  EXPECT_TRUE(at(0.5));
  for (double x : {-0.05, 0.05, -0.09, 0.0, -0.09, 0.09}) EXPECT_TRUE(at(x)) << x;
  EXPECT_FALSE(at(-0.11));  // past the far edge of the band
  for (double x : {0.05, -0.05, 0.09, 0.0, 0.09, -0.09}) EXPECT_FALSE(at(x)) << x;
  EXPECT_TRUE(at(0.11));
}

TEST_P(HysteresisTest, WithoutABandTheSameOscillationFlips) {
  const auto [op, side] = GetParam();
  const Playbook playbook = playbook_with({ball_x(op, 0)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(side * 0.05), 0);
  EXPECT_TRUE(predicates.value(0));
  predicates.update(ball_at(side * -0.05), 0.01);
  EXPECT_FALSE(predicates.value(0));
}

TEST_P(HysteresisTest, FirstEvaluationIsThePlainComparison) {
  const auto [op, side] = GetParam();
  const Playbook playbook = playbook_with({ball_x(op, 0, 0.2)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(side * -0.05), 0);
  EXPECT_FALSE(predicates.value(0));  // plain: on the false side
  predicates.update(ball_at(side * 0.05), 0.01);
  EXPECT_FALSE(predicates.value(0));  // now the band holds it false
  predicates.update(ball_at(side * 0.15), 0.02);
  EXPECT_TRUE(predicates.value(0));
}

INSTANTIATE_TEST_SUITE_P(EveryComparison, HysteresisTest,
                         ::testing::Values(BandCase{Op::Lt, -1}, BandCase{Op::Le, -1},
                                           BandCase{Op::Gt, 1}, BandCase{Op::Ge, 1}),
                         [](const auto& test) {
                           switch (test.param.op) {
                             case Op::Lt:
                               return std::string("Lt");
                             case Op::Le:
                               return std::string("Le");
                             case Op::Gt:
                               return std::string("Gt");
                             default:
                               return std::string("Ge");
                           }
                         });

// Exactly at the band's edges the comparison keeps its own strictness: `<` leaves true at
// a >= b + band/2, `<=` only past it.
TEST(PredicateEvaluatorTest, BandEdgesKeepTheComparisonsStrictness) {
  struct Edge {
    Op op;
    double start;  // puts the state on one side
    double edge;   // exactly at the band's edge
    bool expected;
  };
  const Edge edges[] = {
      {Op::Lt, -1, 0.1, false}, {Op::Le, -1, 0.1, true},  // leaving true
      {Op::Gt, 1, -0.1, false}, {Op::Ge, 1, -0.1, true},
      {Op::Lt, 1, -0.1, false}, {Op::Le, 1, -0.1, true},  // becoming true
      {Op::Gt, -1, 0.1, false}, {Op::Ge, -1, 0.1, true},
  };
  for (const Edge& edge : edges) {
    const Playbook playbook = playbook_with({ball_x(edge.op, 0, 0.2)});
    PredicateEvaluator predicates(playbook);
    predicates.update(ball_at(edge.start), 0);
    predicates.update(ball_at(edge.edge), 0.01);
    EXPECT_EQ(predicates.value(0), edge.expected)
        << static_cast<int>(edge.op) << " from " << edge.start << " to " << edge.edge;
  }
}

TEST(PredicateEvaluatorTest, BandAroundANonZeroThreshold) {
  const Playbook playbook = playbook_with({ball_x(Op::Gt, 2, 1.0)});  // dead band 1.5 .. 2.5
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(3), 0);
  EXPECT_TRUE(predicates.value(0));
  predicates.update(ball_at(1.6), 0.01);
  EXPECT_TRUE(predicates.value(0));
  predicates.update(ball_at(1.5), 0.02);
  EXPECT_FALSE(predicates.value(0));
  predicates.update(ball_at(2.4), 0.03);
  EXPECT_FALSE(predicates.value(0));
  predicates.update(ball_at(2.6), 0.04);
  EXPECT_TRUE(predicates.value(0));
}

TEST(PredicateEvaluatorTest, HoldIgnoresAShorterChange) {
  const double dt = 0.125;  // exact in binary, so the times below are exact
  const Playbook playbook = playbook_with({ball_x(Op::Gt, 0, 0, /*hold=*/1.0)});
  PredicateEvaluator predicates(playbook);
  int tick = 0;
  auto at = [&](double x) {
    predicates.update(ball_at(x), dt * tick++);
    return predicates.value(0);
  };
  EXPECT_FALSE(at(-1));                             // t = 0: adopted as it is
  for (int i = 0; i < 7; ++i) EXPECT_FALSE(at(1));  // t = 0.125 .. 0.875: raw true for 0.75 s
  EXPECT_FALSE(at(-1));                             // back before a full second: ignored
  EXPECT_FALSE(predicates.raw_value(0));
  for (int i = 0; i < 8; ++i) EXPECT_FALSE(at(1)) << i;  // t = 1.125 .. 2.0: 0.875 s so far
  EXPECT_TRUE(at(1));                                    // t = 2.125: 1 s since 1.125: adopted
  EXPECT_TRUE(at(-1));                                   // and the way back is held as well
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(at(-1));
  EXPECT_FALSE(at(-1));
}

TEST(PredicateEvaluatorTest, FlickeringRestartsTheHold) {
  const Playbook playbook = playbook_with({ball_x(Op::Gt, 0, 0, /*hold=*/0.5)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(-1), 0);
  // Raw true for 0.4 s at a time, then false for one update: never adopted.
  double now = 0;
  for (int cycle = 0; cycle < 10; ++cycle) {
    for (int i = 0; i < 4; ++i) {
      predicates.update(ball_at(1), now += 0.125);
      EXPECT_FALSE(predicates.value(0));
    }
    predicates.update(ball_at(-1), now += 0.125);
    EXPECT_FALSE(predicates.value(0));
  }
}

TEST(PredicateEvaluatorTest, TheFirstUpdateAdoptsTheRawValue) {
  const Playbook playbook = playbook_with({ball_x(Op::Gt, 0, 0, /*hold=*/5.0)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(1), 100);
  EXPECT_TRUE(predicates.value(0));
}

TEST(PredicateEvaluatorTest, ZeroHoldAdoptsAtOnce) {
  const Playbook playbook = playbook_with({ball_x(Op::Gt, 0)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(-1), 0);
  predicates.update(ball_at(1), 0.01);
  EXPECT_TRUE(predicates.value(0));
}

TEST(PredicateEvaluatorTest, ResetForgetsHysteresisAndHold) {
  const Playbook playbook = playbook_with({ball_x(Op::Lt, 0, 0.2), ball_x(Op::Gt, 0, 0, 10)});
  PredicateEvaluator predicates(playbook);
  predicates.update(ball_at(-1), 0);
  predicates.update(ball_at(0.05), 1);
  EXPECT_TRUE(predicates.value(0));   // held by the band
  EXPECT_FALSE(predicates.value(1));  // held by HOLD
  predicates.reset();
  EXPECT_FALSE(predicates.value(0));
  predicates.update(ball_at(0.05), 0);
  EXPECT_FALSE(predicates.value(0));  // plain comparison again
  EXPECT_TRUE(predicates.value(1));   // adopted at once again
}

TEST(PredicateEvaluatorTest, Applicable) {
  // 0: half == 2   1: ourScore > theirScore   2: possession == theirs
  Tape half;
  const auto h = half.feature(Feature::Half);
  const auto two = half.number(2);
  half.op(Op::Eq, h, two);
  Tape ahead;
  const auto ours = ahead.feature(Feature::OurScore);
  const auto theirs = ahead.feature(Feature::TheirScore);
  ahead.compare(Op::Gt, ours, theirs);
  Tape lost;
  const auto possession = lost.feature(Feature::Possession);
  const auto their_ball = lost.possession(PossessionValue::Theirs);
  lost.op(Op::Eq, possession, their_ball);
  const Playbook playbook = playbook_with(
      {predicate("secondHalf", half), predicate("winning", ahead), predicate("theirBall", lost)});

  Play always;
  Play play;  // secondHalf, or winning and not theirBall
  play.applicable = {{Literal{0, false}}, {Literal{1, false}, Literal{2, true}}};

  struct Case {
    int half;
    int our_score;
    PossessionValue possession;
    bool expected;
  };
  const Case cases[] = {
      {1, 0, PossessionValue::None, false},  {2, 0, PossessionValue::None, true},
      {1, 1, PossessionValue::None, true},   {1, 1, PossessionValue::Theirs, false},
      {2, 1, PossessionValue::Theirs, true}, {1, 1, PossessionValue::Ours, true},
  };
  PredicateEvaluator predicates(playbook);
  double now = 0;
  for (const Case& c : cases) {
    TeamFeatures team;
    team.half = c.half;
    team.our_score = c.our_score;
    team.possession = c.possession;
    predicates.update(team, now += 1);
    EXPECT_EQ(predicates.applicable(play), c.expected)
        << c.half << " " << c.our_score << " " << static_cast<int>(c.possession);
    EXPECT_TRUE(predicates.applicable(always));
  }
}

TEST(PredicateEvaluatorTest, UtilitiesReadRobotFeaturesAndPredicates) {
  const Playbook playbook = sample_playbook();
  PredicateEvaluator predicates(playbook);
  TeamFeatures team;
  team.field_length = 6;
  team.field_width = 4;
  team.possession = PossessionValue::Ours;
  predicates.update(team, 0);
  ASSERT_TRUE(predicates.value(3));  // possessionOurs

  RobotFeatures robot;
  robot.time_to_ball = 2;
  robot.has_ball = true;
  robot.holds_role = true;
  robot.number = 2;
  // AttackWithBall: -timeToBall + if(self.hasBall, 10, 0) + if(self.holdsRole, 0.5, 0)
  EXPECT_EQ(predicates.utility(playbook.roles[7], team, robot), 8.5);
  // AttackWithoutBall: -distance(self, if(possessionOurs, theirGoal, ourGoal)) / self.number
  EXPECT_EQ(predicates.utility(playbook.roles[8], team, robot), -1.5);
  robot.position = {-3, 0};
  EXPECT_EQ(predicates.utility(playbook.roles[0], team, robot), 0);  // Goalkeeper, on our goal

  // Through the free function: without predicates, possessionOurs reads false.
  EvalScratch scratch(playbook);
  robot.position = {0, 0};
  EXPECT_EQ(evaluate_number(playbook.roles[8].utility, team, &robot, nullptr, scratch), -1.5);
  robot.position = {3, 0};
  EXPECT_EQ(evaluate_number(playbook.roles[8].utility, team, &robot, &predicates, scratch), 0);
  EXPECT_EQ(evaluate_number(playbook.roles[8].utility, team, &robot, nullptr, scratch), -3);
}

TEST(PredicateEvaluatorTest, SteadyStateDoesNotAllocate) {
  const Playbook playbook = sample_playbook();
  PredicateEvaluator predicates(playbook);
  EvalScratch scratch(playbook);
  TeamFeatures team;
  team.field_length = 6;
  team.field_width = 4;
  RobotFeatures robot;
  double sink = 0;
  const long before = g_allocations.load();
  for (int tick = 0; tick < 1000; ++tick) {
    team.ball = {(tick % 100) * 0.06 - 3, (tick % 7) * 0.5 - 1.5};
    team.possession = static_cast<PossessionValue>(tick % 3);
    predicates.update(team, tick * 0.01);
    for (const Play& play : playbook.plays) sink += predicates.applicable(play) ? 1 : 0;
    for (const Role& role : playbook.roles) {
      sink += predicates.utility(role, team, robot);
      sink += evaluate_number(role.utility, team, &robot, &predicates, scratch);
    }
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_NE(sink, 0);
}

}  // namespace
}  // namespace huddle::ir
