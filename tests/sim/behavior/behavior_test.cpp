// The region-based behaviours: chase in the region, position outside it, the non-interference
// rule, dribbling and shooting, seeking a lost ball, and the robot's limits.
#include "sim/behavior/behavior.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <vector>

#include "sim/common/random.h"

namespace huddle::sim::behavior {
namespace {

using Eigen::Vector2d;

constexpr double kPi = std::numbers::pi;

ir::Region region(double x0, double y0, double x1, double y1) { return {x0, y0, x1, y1}; }

BehaviorInput input(ir::Behavior behavior, const ir::Region& r, const Vector2d& self,
                    const Vector2d& ball) {
  BehaviorInput in;
  in.number = 1;
  in.behavior = behavior;
  in.region = r;
  in.self.position = self;
  in.self.heading = std::atan2(ball.y() - self.y(), ball.x() - self.x());
  in.ball.known = true;
  in.ball.ever_known = true;
  in.ball.position = ball;
  return in;
}

bool in_goal_area(const Vector2d& p, const physics::FieldSpec& f) {
  return p.x() < -f.length / 2 + f.goal_area_depth && std::abs(p.y()) < f.goal_area_width / 2;
}

// One behaviour, a region, a ball inside it and one outside it.
struct RegionCase {
  const char* name;
  ir::Behavior behavior;
  ir::Region region;
  Vector2d self;
  Vector2d inside;
  Vector2d outside;
};

void PrintTo(const RegionCase& c, std::ostream* os) { *os << c.name; }

class RegionRuleTest : public testing::TestWithParam<RegionCase> {};

TEST_P(RegionRuleTest, ChasesTheBallInItsRegion) {
  const RegionCase& c = GetParam();
  const BehaviorDecision d = decide(input(c.behavior, c.region, c.self, c.inside));
  EXPECT_EQ(d.action, ActionType::Chase);
  EXPECT_TRUE(d.ball_in_region);
  // Heading for the ball: the command brings it closer.
  EXPECT_GT(d.command.velocity.dot(c.inside - c.self), 0);
}

TEST_P(RegionRuleTest, TakesAPositionInsideItsRegionWhenTheBallIsOutside) {
  const RegionCase& c = GetParam();
  const BehaviorInput in = input(c.behavior, c.region, c.self, c.outside);
  const BehaviorDecision d = decide(in);
  EXPECT_TRUE(d.action == ActionType::Move || d.action == ActionType::Turn)
      << static_cast<int>(d.action);
  EXPECT_FALSE(d.ball_in_region);
  const Box box = region_box(c.region, in.field);
  EXPECT_TRUE(box.contains(d.target, 1e-9)) << d.target.transpose() << " outside "
                                            << box.min.transpose() << " .. " << box.max.transpose();
  // It faces the ball, to keep it in its camera's narrow cone.
  ASSERT_TRUE(d.command.heading.has_value());
  EXPECT_NEAR(*d.command.heading,
              std::atan2(c.outside.y() - c.self.y(), c.outside.x() - c.self.x()), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    EveryChasingBehavior, RegionRuleTest,
    testing::Values(
        RegionCase{"KeepGoal",
                   ir::Behavior::KeepGoal,
                   region(-1, -0.5, -0.7, 0.5),
                   {-2.8, 0},
                   {-2.5, 0.3},
                   {0.5, 1.0}},
        RegionCase{"Defend",
                   ir::Behavior::Defend,
                   region(-1, -1, 0.1, 1),
                   {-1.5, 0},
                   {-0.8, 0.6},
                   {1.5, -0.5}},
        RegionCase{"Guard",
                   ir::Behavior::Guard,
                   region(-1, -0.7, -0.45, 0.7),
                   {-2.0, 0},
                   {-2.3, 0.9},
                   {0.5, 0}},
        RegionCase{"Support",
                   ir::Behavior::Support,
                   region(-0.6, -1, 0.6, 1),
                   {0, 0},
                   {1.0, 0.5},
                   {2.5, 0.4}},
        RegionCase{
            "Roam", ir::Behavior::Roam, region(-1, -1, 0, 1), {-1, 0}, {-1.5, 1.0}, {2.0, -1.0}},
        RegionCase{"Attack",
                   ir::Behavior::Attack,
                   region(-0.2, -1, 1, 1),
                   {0.5, 0},
                   {1.8, -0.7},
                   {-2.0, 0.5}},
        RegionCase{"Intercept",
                   ir::Behavior::Intercept,
                   region(-1, -1, 0.2, 1),
                   {-1, 0},
                   {-0.2, 1.2},
                   {2.0, 0}},
        RegionCase{"Dribble",
                   ir::Behavior::Dribble,
                   region(-0.5, -1, 1, 1),
                   {0, 0},
                   {1.5, 0},
                   {-2.5, 1.0}}),
    [](const testing::TestParamInfo<RegionCase>& param) { return std::string(param.param.name); });

TEST(BehaviorTest, AdvanceNeverChasesAndMovesUpAheadOfTheBall) {
  const Vector2d ball(0.5, 0.8);
  const BehaviorDecision d =
      decide(input(ir::Behavior::Advance, region(0, -1, 1, 1), {0.3, -0.5}, ball));
  EXPECT_NE(d.action, ActionType::Chase);
  EXPECT_GT(d.target.x(), ball.x());
  EXPECT_LT(d.target.y(), 0);  // the other side of the field from the ball, its own side
}

TEST(BehaviorTest, GuardEngagesOnlyABallDeepInItsRegion) {
  const ir::Region r = region(-1, -0.7, -0.45, 0.7);  // x from -3 to -1.35 m
  EXPECT_EQ(decide(input(ir::Behavior::Guard, r, {-2.2, 0}, {-2.3, 0.9})).action,
            ActionType::Chase);
  const BehaviorDecision shallow = decide(input(ir::Behavior::Guard, r, {-2.2, 0}, {-1.5, 0.2}));
  EXPECT_NE(shallow.action, ActionType::Chase);
  EXPECT_TRUE(shallow.ball_in_region);
}

TEST(BehaviorTest, ABallOnTheRegionEdgeDoesNotFlipAChasingRobot) {
  const ir::Region r = region(-1, -1, 0, 1);  // up to x = 0
  BehaviorInput in = input(ir::Behavior::Defend, r, {-1, 0}, {0.1, 0});
  EXPECT_NE(decide(in).action, ActionType::Chase);  // just outside: not taken up
  in.previous_action = ActionType::Chase;
  EXPECT_EQ(decide(in).action, ActionType::Chase);  // but not given up either
  in.ball.position = {0.5, 0};
  EXPECT_NE(decide(in).action, ActionType::Chase);  // well outside: given up
}

TEST(BehaviorTest, RegionsScaleWithTheField) {
  const ir::Region striker = region(-0.2, -1, 1, 1);
  BehaviorInput in = input(ir::Behavior::Attack, striker, {0, 0}, {-1.0, 0});
  EXPECT_NE(decide(in).action, ActionType::Chase);  // 6 m field: the region starts at -0.6 m
  in.field.length = 12;
  in.field.width = 8;
  EXPECT_EQ(decide(in).action, ActionType::Chase);  // 12 m field: at -1.2 m
}

// --- Positioning objectives ----------------------------------------------------------------

// The goalkeeper stands between the ball and the centre of our goal, off its line by half a
// mouth, so that it covers the mouth as the ball sees it; never wider than the mouth. (It used
// to stand on the goal line at the ball's y, which left the far side of the mouth open to a
// ball coming in at an angle: legged teams scored 17 goals a match past it.)
TEST(BehaviorTest, GoalkeeperStandsBetweenTheBallAndTheGoal) {
  const ir::Region r = region(-1, -0.5, -0.7, 0.5);
  const physics::FieldSpec f;
  const Vector2d goal(-f.length / 2, 0);
  for (const Vector2d& ball : {Vector2d(0, 0.3), Vector2d(-1.5, 0.8), Vector2d(-1.9, -0.6)}) {
    const BehaviorDecision d = decide(input(ir::Behavior::KeepGoal, r, {-2.8, 0}, ball));
    const Vector2d to_ball = ball - goal;
    const Vector2d to_target = d.target - goal;
    EXPECT_NEAR(to_ball.x() * to_target.y() - to_ball.y() * to_target.x(), 0, 1e-9)
        << "off the line from the goal to " << ball.transpose();
    EXPECT_GT(d.target.x(), goal.x());
    EXPECT_LT(d.target.x(), -f.length / 2 + f.goal_area_depth);
  }
  const BehaviorDecision wide = decide(input(ir::Behavior::KeepGoal, r, {-2.8, 0}, {-2.5, -1.8}));
  EXPECT_LT(wide.target.y(), 0);
  EXPECT_GE(wide.target.y(), -f.goal_width / 2);  // never beside the goal mouth
}

// A straight shot at the far side of the mouth: the keeper goes where the ball will cross its
// line, and a robot standing there (the ball rolled along its path) blocks it.
TEST(BehaviorTest, GoalkeeperBlocksAStraightShot) {
  const ir::Region r = region(-1, -0.5, -0.7, 0.5);
  BehaviorInput in = input(ir::Behavior::KeepGoal, r, {-2.6, 0.2}, {-1.5, 0.5});
  in.ball.velocity = Vector2d(-1.5, -0.9).normalized() * 2.5;  // at the far post, y = -0.16
  const BehaviorDecision d = decide(in);
  const Vector2d ball = in.ball.position;
  const Vector2d v = in.ball.velocity;
  const double on_path = ball.y() + v.y() * (d.target.x() - ball.x()) / v.x();
  EXPECT_NEAR(d.target.y(), on_path, in.robot.radius / 2);
  EXPECT_LT(d.target.y(), 0);  // across the mouth from where it stood
  EXPECT_LT(d.command.velocity.y(), 0);
}

TEST(BehaviorTest, DefenderStandsBetweenTheBallAndOurGoal) {
  const Vector2d ball(1.5, 1.0);
  const Vector2d goal(-3, 0);
  const BehaviorDecision d =
      decide(input(ir::Behavior::Defend, region(-1, -1, 0.1, 1), {0, 0}, ball));
  const Vector2d to_ball = ball - goal;
  const Vector2d to_target = d.target - goal;
  EXPECT_NEAR(to_ball.x() * to_target.y() - to_ball.y() * to_target.x(), 0, 1e-9);  // on the line
  EXPECT_GT(to_target.dot(to_ball), 0);
  EXPECT_LT(to_target.norm(), to_ball.norm());
}

TEST(BehaviorTest, GuardWaitsJustInFrontOfOurGoal) {
  const physics::FieldSpec f;
  const BehaviorDecision d =
      decide(input(ir::Behavior::Guard, region(-1, -0.7, -0.45, 0.7), {-1.5, 0}, {1.0, 0.5}));
  EXPECT_FALSE(in_goal_area(d.target, f));
  EXPECT_LT(d.target.x(), -f.length / 2 + f.goal_area_depth + 0.5);
  EXPECT_GT(d.target.y(), 0);  // towards the ball's side
}

TEST(BehaviorTest, SupporterWaitsBehindAndBesideTheBall) {
  const Vector2d ball(2.5, 0.2);  // outside the midfield region (up to x = 1.8 m)
  const BehaviorDecision d =
      decide(input(ir::Behavior::Support, region(-0.6, -1, 0.6, 1), {0, -1}, ball));
  EXPECT_LT(d.target.x(), ball.x());
  EXPECT_LT(d.target.y(), ball.y() - 0.3);  // beside it, on the robot's own side
}

TEST(BehaviorTest, AttackerWaitsAheadOfTheBall) {
  const Vector2d ball(-2.0, 0.5);
  const BehaviorDecision d =
      decide(input(ir::Behavior::Attack, region(-0.2, -1, 1, 1), {1, 0}, ball));
  EXPECT_GT(d.target.x(), ball.x());
}

TEST(BehaviorTest, RoamerGoesWhereTheBallIsGoing) {
  BehaviorInput in = input(ir::Behavior::Roam, region(-1, -1, 1, 1), {0, -1.5}, {1.0, 0});
  in.teammates = {};
  // A teammate is on the ball, so the roamer positions rather than chases.
  TeammateInfo mate;
  mate.number = 2;
  mate.reported = true;
  mate.position = {1.2, 0};
  mate.heading = kPi;
  mate.action = ActionType::Chase;
  const std::vector<TeammateInfo> mates{mate};
  in.teammates = mates;
  const BehaviorDecision still = decide(in);
  in.ball.velocity = {0, -1.0};  // rolling towards the roamer's side
  const BehaviorDecision rolling = decide(in);
  EXPECT_NE(still.action, ActionType::Chase);
  EXPECT_NE(rolling.action, ActionType::Chase);
  EXPECT_LT(rolling.target.y(), still.target.y() - 0.3);
}

TEST(BehaviorTest, FieldPlayersKeepOutOfOurGoalAreaWhenThereIsAGoalkeeper) {
  const physics::FieldSpec f;
  BehaviorInput in = input(ir::Behavior::Defend, region(-1, -1, 0.1, 1), {-1.5, 0.2}, {-2.7, 0.1});
  TeammateInfo keeper;
  keeper.number = 1;
  keeper.reported = true;
  keeper.position = {-2.8, 0};
  keeper.heading = 0;
  keeper.behavior = ir::Behavior::KeepGoal;
  keeper.region = region(-1, -0.5, -0.7, 0.5);
  const std::vector<TeammateInfo> mates{keeper};
  in.number = 2;
  in.teammates = mates;
  const BehaviorDecision d = decide(in);
  EXPECT_NE(d.action, ActionType::Chase);
  EXPECT_FALSE(in_goal_area(d.target, f)) << d.target.transpose();
}

// A ball near our goal area's edge, with a goalkeeper and a defender beside it.
struct EdgeOfTheArea {
  TeammateInfo keeper;
  TeammateInfo defender;
  EdgeOfTheArea() {
    keeper.number = 1;
    keeper.reported = true;
    keeper.position = {-2.8, -0.2};
    keeper.heading = 0;
    keeper.behavior = ir::Behavior::KeepGoal;
    keeper.region = region(-1, -0.5, -0.7, 0.5);
    defender.number = 2;
    defender.reported = true;
    defender.position = {-2.2, -0.04};
    defender.heading = -kPi / 2;
    defender.action = ActionType::Move;
    defender.behavior = ir::Behavior::Defend;
    defender.region = region(-1, -1, 0.1, 1);
  }
  BehaviorDecision decide_as(const TeammateInfo& self, const TeammateInfo& mate,
                             const Vector2d& ball) const {
    BehaviorInput in = input(*self.behavior, self.region, self.position, ball);
    in.number = self.number;
    const std::vector<TeammateInfo> mates{mate};
    in.teammates = mates;
    return decide(in);
  }
};

// A ball 0.16 m beyond the area's front edge (x = -2.35) can be taken from behind only from
// inside the area. The defender beside it used to chase it to a point that the goal-area rule
// moved back onto the defender itself: it stood still, for minutes of a match (the referee
// drops a stalled ball where it lies). Now it takes the ball along the edge.
TEST(BehaviorTest, ABallBesideOurGoalAreaIsTakenAlongItsEdge) {
  const EdgeOfTheArea area;
  const BehaviorDecision d = area.decide_as(area.defender, area.keeper, {-2.19, -0.41});
  EXPECT_EQ(d.action, ActionType::Chase);
  EXPECT_GT((d.target - area.defender.position).norm(), 0.1) << d.target.transpose();
  EXPECT_LT(d.command.velocity.y(), 0);  // onto the ball, to push it out towards the touchline
}

// Closer to the edge than a robot's radius, a field player cannot even stand level with the
// ball: it leaves it to the goalkeeper, which goes for it whatever the defender's region says.
TEST(BehaviorTest, ABallAtTheEdgeOfOurGoalAreaIsTheGoalkeepers) {
  const EdgeOfTheArea area;
  const Vector2d ball(-2.25, -0.41);
  EXPECT_NE(area.decide_as(area.defender, area.keeper, ball).action, ActionType::Chase);
  EXPECT_EQ(area.decide_as(area.keeper, area.defender, ball).action, ActionType::Chase);
}

// --- Non-interference ------------------------------------------------------------------------

// What robot `self` of `robots` believes when every robot's view is the same: its own pose, the
// others as reported (pose, action, role), the same ball.
struct Robot {
  int number;
  perception::Pose pose;
  ActionType previous;
};

BehaviorInput shared_view(const std::vector<Robot>& robots, std::size_t self, const Vector2d& ball,
                          ir::Behavior behavior, const ir::Region& r,
                          std::vector<TeammateInfo>& storage) {
  BehaviorInput in = input(behavior, r, robots[self].pose.position, ball);
  in.number = robots[self].number;
  in.self = robots[self].pose;
  in.previous_action = robots[self].previous;
  storage.clear();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (i == self) continue;
    TeammateInfo mate;
    mate.number = robots[i].number;
    mate.reported = true;
    mate.position = robots[i].pose.position;
    mate.heading = robots[i].pose.heading;
    mate.action = robots[i].previous;
    mate.behavior = behavior;
    mate.region = r;
    storage.push_back(mate);
  }
  in.teammates = storage;
  return in;
}

int chasers(const std::vector<Robot>& robots, const Vector2d& ball, ir::Behavior behavior,
            const ir::Region& r) {
  int count = 0;
  std::vector<TeammateInfo> storage;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (decide(shared_view(robots, i, ball, behavior, r, storage)).action == ActionType::Chase) {
      ++count;
    }
  }
  return count;
}

TEST(NonInterferenceTest, OfTwoRobotsEquallyFarFromTheBallTheLowerNumberChases) {
  const Vector2d ball(0, 0);
  const std::vector<Robot> robots{{1, {{-0.8, 0}, 0}, ActionType::Chase},
                                  {2, {{0.8, 0}, kPi}, ActionType::Chase}};
  std::vector<TeammateInfo> storage;
  const ir::Region whole = region(-1, -1, 1, 1);
  const BehaviorDecision one =
      decide(shared_view(robots, 0, ball, ir::Behavior::Attack, whole, storage));
  const BehaviorDecision two =
      decide(shared_view(robots, 1, ball, ir::Behavior::Attack, whole, storage));
  EXPECT_EQ(one.action, ActionType::Chase);
  EXPECT_NE(two.action, ActionType::Chase);
  EXPECT_TRUE(two.yielded);
  // The one that backs off stays out of the chaser's way.
  EXPECT_GE((two.target - ball).norm(),
            clearance_distance(physics::RobotSpec{}, BehaviorParams{}) - 1e-9);
}

TEST(NonInterferenceTest, AClearlyCloserTeammateTakesTheBallWhateverItsNumber) {
  const Vector2d ball(1.0, 0);
  const std::vector<Robot> robots{{1, {{-1.5, 0}, 0}, ActionType::Move},
                                  {2, {{0.7, 0}, 0}, ActionType::Move}};
  std::vector<TeammateInfo> storage;
  const ir::Region whole = region(-1, -1, 1, 1);
  EXPECT_NE(decide(shared_view(robots, 0, ball, ir::Behavior::Support, whole, storage)).action,
            ActionType::Chase);
  EXPECT_EQ(decide(shared_view(robots, 1, ball, ir::Behavior::Support, whole, storage)).action,
            ActionType::Chase);
}

TEST(NonInterferenceTest, ARobotAlreadyChasingKeepsTheBallAgainstANearTie) {
  // Robot 2 chases; robot 1 is a little closer (0.05 m, well inside the margin).
  const Vector2d ball(0, 0);
  const std::vector<Robot> robots{{1, {{-0.75, 0}, 0}, ActionType::Move},
                                  {2, {{0.8, 0}, kPi}, ActionType::Chase}};
  std::vector<TeammateInfo> storage;
  const ir::Region whole = region(-1, -1, 1, 1);
  EXPECT_NE(decide(shared_view(robots, 0, ball, ir::Behavior::Attack, whole, storage)).action,
            ActionType::Chase);
  EXPECT_EQ(decide(shared_view(robots, 1, ball, ir::Behavior::Attack, whole, storage)).action,
            ActionType::Chase);
}

TEST(NonInterferenceTest, WithTheSameViewExactlyOneRobotChases) {
  Random random(7);
  const ir::Region whole = region(-1, -1, 1, 1);
  const ir::Behavior behaviors[] = {ir::Behavior::Attack, ir::Behavior::Roam, ir::Behavior::Support,
                                    ir::Behavior::Intercept};
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 3);  // 2, 3 or 4 robots
    std::vector<Robot> robots;
    for (std::size_t i = 0; i < n; ++i) {
      Robot r{static_cast<int>(i) + 1,
              {{random.uniform(-2.8, 2.8), random.uniform(-1.8, 1.8)}, random.uniform(-kPi, kPi)},
              random.chance(0.5) ? ActionType::Chase : ActionType::Move};
      // Some exact ties in time to the ball: mirror images of robot 1.
      if (i == 1 && trial % 4 == 0) {
        r.pose = {Vector2d(-robots[0].pose.position.x(), robots[0].pose.position.y()),
                  perception::wrap_angle(kPi - robots[0].pose.heading)};
        r.previous = robots[0].previous;
      }
      robots.push_back(r);
    }
    const Vector2d ball = trial % 4 == 0
                              ? Vector2d(0, random.uniform(-1.8, 1.8))
                              : Vector2d(random.uniform(-2.8, 2.8), random.uniform(-1.8, 1.8));
    const ir::Behavior behavior = behaviors[trial % 4];
    ASSERT_EQ(chasers(robots, ball, behavior, whole), 1) << "trial " << trial;
  }
}

TEST(NonInterferenceTest, ATeammateWhoseRegionLacksTheBallDoesNotMakeItBackOff) {
  const Vector2d ball(1.0, 0);
  BehaviorInput in = input(ir::Behavior::Attack, region(-0.2, -1, 1, 1), {0, 0}, ball);
  in.number = 2;
  TeammateInfo defender;
  defender.number = 1;
  defender.reported = true;
  defender.position = {0.9, 0.2};  // closer, but its region ends at x = -0.6
  defender.heading = 0;
  defender.action = ActionType::Move;
  defender.behavior = ir::Behavior::Defend;
  defender.region = region(-1, -1, -0.2, 1);
  const std::vector<TeammateInfo> mates{defender};
  in.teammates = mates;
  EXPECT_EQ(decide(in).action, ActionType::Chase);
  // Once it reports going for the ball, it does.
  std::vector<TeammateInfo> chasing = mates;
  chasing[0].action = ActionType::Chase;
  in.teammates = chasing;
  EXPECT_NE(decide(in).action, ActionType::Chase);
}

TEST(NonInterferenceTest, ATeammateOnlySeenAtTheBallMakesItBackOff) {
  // No radio: the robot sees a robot in its own colour on the ball.
  const Vector2d ball(1.0, 0.5);
  BehaviorInput in = input(ir::Behavior::Attack, region(-1, -1, 1, 1), {-1, 0}, ball);
  TeammateInfo seen;
  seen.position = {1.2, 0.6};
  const std::vector<TeammateInfo> at_ball{seen};
  in.teammates = at_ball;
  EXPECT_NE(decide(in).action, ActionType::Chase);
  // One seen far from the ball is no reason to hold back.
  std::vector<TeammateInfo> away = at_ball;
  away[0].position = {2.5, -1.5};
  in.teammates = away;
  EXPECT_EQ(decide(in).action, ActionType::Chase);
}

TEST(NonInterferenceTest, ATeammateWithTheBallIsLeftToIt) {
  BehaviorInput in = input(ir::Behavior::Intercept, region(-1, -1, 1, 1), {0.5, 0}, {0.6, 0});
  in.number = 1;
  TeammateInfo holder;
  holder.number = 3;
  holder.reported = true;
  holder.has_ball = true;
  holder.position = {0.85, 0};
  holder.heading = 0;
  holder.action = ActionType::Dribble;
  const std::vector<TeammateInfo> mates{holder};
  in.teammates = mates;
  EXPECT_TRUE(yields_to_teammate(in, {}));
  EXPECT_NE(decide(in).action, ActionType::Chase);
}

// --- With the ball -----------------------------------------------------------------------------

BehaviorInput holding(const Vector2d& self, double heading) {
  BehaviorInput in;
  in.behavior = ir::Behavior::Attack;
  in.region = region(-1, -1, 1, 1);
  in.self = {self, heading};
  in.has_ball = true;
  in.ball.known = true;
  in.ball.ever_known = true;
  const double reach = in.robot.radius + in.ball_spec.radius + 0.01;
  in.ball.position = self + perception::direction(heading) * reach;
  return in;
}

TEST(WithBallTest, DribblesTowardsTheirGoalFromFarAway) {
  const BehaviorInput in = holding({-1.0, 0.3}, 0.1);
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Dribble);
  EXPECT_TRUE(d.command.dribble);
  EXPECT_FALSE(d.command.kick);
  EXPECT_GT(d.command.velocity.x(), 0);
  EXPECT_LE(d.command.velocity.norm(), in.robot.dribble_speed + 1e-12);
}

TEST(WithBallTest, ShootsWhenInRangeAndAimedAtTheGoal) {
  const BehaviorInput in = holding({1.6, 0.1}, 0.0);
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Shoot);
  EXPECT_TRUE(d.command.kick);
  EXPECT_GT(d.command.kick_direction.x(), 0);
  EXPECT_GT(d.command.kick_speed, 0);
  EXPECT_LE(d.command.kick_speed, in.robot.kick_speed);
}

// The shot's range comes from the kick and the ball's rolling, not from the legged field: a
// middle-size robot's 5 m/s kick of a football still has half its pace after 9.5 m, so with a
// clear line from 6 m out it shoots (a range of 35 % of the field, 4.2 m, kept it dribbling
// into the defence, and middle-size teams shot at 0.1 % of their time with the ball).
TEST(WithBallTest, TheShotsRangeComesFromTheKickAndTheBall) {
  const physics::Profile midsize = physics::midsize_profile();
  BehaviorInput in = holding({0, 0.2}, 0.0);
  in.field = midsize.field;
  in.ball_spec = midsize.ball;
  in.robot = midsize.robot;
  in.ball.position = in.self.position + Vector2d(in.robot.radius + in.ball_spec.radius + 0.01, 0);
  const double range = shoot_range(in.robot, in.ball_spec, in.field.length, {});
  EXPECT_NEAR(range, 9.53, 0.01);
  EXPECT_NEAR(shoot_range(physics::RobotSpec{}, physics::BallSpec{}, 6.0, {}), 2.38, 0.01);
  in.self.position.x() = in.field.length / 2 - 6.0;
  in.ball.position.x() += in.self.position.x();
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Shoot);
  EXPECT_TRUE(d.command.kick);
}

TEST(WithBallTest, DoesNotShootWideOfTheGoal) {
  const BehaviorDecision d = decide(holding({1.6, 0.1}, 1.2));  // in range, facing the touchline
  EXPECT_EQ(d.action, ActionType::Dribble);
  EXPECT_FALSE(d.command.kick);
  ASSERT_TRUE(d.command.heading.has_value());
  EXPECT_LT(*d.command.heading, 0.5);  // turning towards the goal
}

TEST(WithBallTest, DribblesUpTheFieldThenShoots) {
  // The robot follows its own commands (a kinematic robot that keeps the ball in front) until it
  // shoots: it dribbles first, shoots in range, and the shot is on target.
  BehaviorInput in = holding({-2.0, 1.0}, 0.8);
  const double dt = 0.01;
  std::vector<ActionType> actions;
  bool shot = false;
  for (int step = 0; step < 6000 && !shot; ++step) {
    const BehaviorDecision d = decide(in);
    if (actions.empty() || actions.back() != d.action) actions.push_back(d.action);
    if (d.action == ActionType::Shoot) {
      shot = true;
      const Vector2d& p = in.self.position;
      const Vector2d k = d.command.kick_direction;
      const double y_at_goal = p.y() + k.y() * (3.0 - p.x()) / k.x();
      EXPECT_LT(std::abs(y_at_goal), in.field.goal_width / 2);
      EXPECT_LE((Vector2d(3, 0) - p).norm(),
                shoot_range(in.robot, in.ball_spec, in.field.length, BehaviorParams{}) + 1e-9);
      break;
    }
    in.self.position += d.command.velocity * dt;
    const double turn = std::clamp(
        perception::wrap_angle(d.command.heading.value_or(in.self.heading) - in.self.heading),
        -in.robot.max_turn_rate * dt, in.robot.max_turn_rate * dt);
    in.self.heading = perception::wrap_angle(in.self.heading + turn);
    in.ball.position = in.self.position + perception::direction(in.self.heading) *
                                              (in.robot.radius + in.ball_spec.radius + 0.01);
    in.previous_action = d.action;
  }
  ASSERT_TRUE(shot);
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0], ActionType::Dribble);
  EXPECT_EQ(actions[1], ActionType::Shoot);
}

TEST(WithBallTest, ARobotWithTheBallBehindItGoesRoundToTakeIt) {
  BehaviorInput in = holding({0, 0}, 0);
  in.ball.position = {-0.2, 0};  // within control distance, but behind the robot
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Chase);
  EXPECT_FALSE(d.command.kick);
}

TEST(WithBallTest, GoalkeeperClearsTheBall) {
  BehaviorInput in = holding({-2.6, 0.2}, 0.3);
  in.behavior = ir::Behavior::KeepGoal;
  in.region = region(-1, -0.5, -0.7, 0.5);
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Shoot);
  EXPECT_TRUE(d.command.kick);
}

TEST(WithBallTest, DoesNotShootIntoAnOpponentInTheWay) {
  BehaviorInput in = holding({1.6, 0.1}, 0.0);  // in range and aimed, as above
  const std::vector<Vector2d> blocker{{2.2, 0.12}};
  in.opponents = blocker;
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Dribble);
  EXPECT_FALSE(d.command.kick);
}

TEST(WithBallTest, AimsPastTheGoalkeeper) {
  // Their goalkeeper stands on the left half of the mouth: the robot turns to the right half.
  BehaviorInput in = holding({1.6, 0.0}, 0.0);
  const std::vector<Vector2d> keeper{{2.85, 0.12}};
  in.opponents = keeper;
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Dribble);
  ASSERT_TRUE(d.command.heading.has_value());
  EXPECT_LT(*d.command.heading, -0.05);
  // Facing the open side, it shoots.
  in.self.heading = std::atan2(-0.2, 1.4);
  in.ball.position = in.self.position + perception::direction(in.self.heading) * 0.2025;
  EXPECT_EQ(decide(in).action, ActionType::Shoot);
}

// A defender standing on the straight line to the goal: the striker turns to a line past it
// (and past the keeper) and, facing that way, shoots. It used to aim only away from the keeper,
// at a line the defender still blocked, and dribbled into the defence instead of shooting.
TEST(WithBallTest, TurnsToAnOpenLinePastADefenderAndShoots) {
  BehaviorInput in = holding({1.0, 0}, 0.0);
  const std::vector<Vector2d> opponents{{2.0, 0.1}, {2.6, 0.0}};  // a defender, the keeper
  in.opponents = opponents;
  const BehaviorDecision first = decide(in);
  EXPECT_EQ(first.action, ActionType::Dribble);  // straight ahead is blocked
  const Vector2d self = in.self.position;
  const Vector2d line = (first.target - self).normalized();
  const double gap = in.robot.radius + in.ball_spec.radius;
  for (const Vector2d& o : opponents) {
    const Vector2d d = o - self;
    EXPECT_GE(std::abs(d.x() * line.y() - d.y() * line.x()), gap) << o.transpose();
  }
  EXPECT_LE(std::abs(first.target.y()), in.field.goal_width / 2);
  in.self.heading = std::atan2(line.y(), line.x());
  in.ball.position = self + line * (in.robot.radius + in.ball_spec.radius + 0.01);
  in.previous_action = first.action;
  const BehaviorDecision turned = decide(in);
  EXPECT_EQ(turned.action, ActionType::Shoot);
  EXPECT_TRUE(turned.command.kick);
}

// A defender with the ball in our half and an opponent on it clears the ball up the field, as
// the goalkeeper does, instead of dribbling at walking pace into the press; unpressed, or with
// an opponent right in front, it dribbles.
TEST(WithBallTest, APressedDefenderInOurHalfClearsTheBall) {
  BehaviorInput in = holding({-1.5, 0.2}, 0.2);
  in.behavior = ir::Behavior::Defend;
  in.region = region(-1, -1, 0.1, 1);
  EXPECT_EQ(decide(in).action, ActionType::Dribble);  // nobody near: it keeps the ball
  const std::vector<Vector2d> press{in.ball.position + Vector2d(0.1, 0.35)};
  in.opponents = press;
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Shoot);
  EXPECT_TRUE(d.command.kick);
  EXPECT_GT(d.command.kick_direction.x(), 0.5);
  const std::vector<Vector2d> blocked{in.ball.position + perception::direction(0.2) * 0.35};
  in.opponents = blocked;
  EXPECT_NE(decide(in).action, ActionType::Shoot);  // it would kick it into the opponent
  in.opponents = press;
  in.behavior = ir::Behavior::Dribble;  // Clockwork Orange's attacker keeps dribbling
  EXPECT_EQ(decide(in).action, ActionType::Dribble);
}

TEST(BehaviorTest, ChasesABallOnTheTouchlineFromBeyondIt) {
  // The robot must get between the ball and the wall to push it up the field and in.
  BehaviorInput in = input(ir::Behavior::Attack, region(-1, -1, 1, 1), {2.0, 1.2}, {2.8, 1.8});
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Chase);
  EXPECT_GT(d.target.y(), in.field.width / 2 - in.robot.radius);  // beyond what the lines allow
  EXPECT_LE(d.target.y(), in.field.width / 2 + in.field.margin - in.robot.radius);
}

TEST(BehaviorTest, AFieldPlayerInOurGoalAreaLeavesItFirst) {
  const physics::FieldSpec f;
  // Pushed into the area; its position is on the other side of it.
  BehaviorInput in = input(ir::Behavior::Defend, region(-1, -1, 0.1, 1), {-2.6, -0.45}, {-1.5, 0});
  const BehaviorDecision d = decide(in);
  EXPECT_FALSE(in_goal_area(d.target, f));
  // Out by the nearer, side edge: not across the area towards its position.
  EXPECT_LT(d.command.velocity.y(), 0);
  // The goalkeeper stays.
  BehaviorInput keeper =
      input(ir::Behavior::KeepGoal, region(-1, -0.5, -0.7, 0.5), {-2.6, -0.3}, {-1.5, 0});
  EXPECT_TRUE(in_goal_area(decide(keeper).target, f));
}

// --- Lost ball -------------------------------------------------------------------------------

TEST(SeekTest, TurnsOnTheSpotThenGoesWhereTheBallWasLastBelieved) {
  BehaviorInput in = input(ir::Behavior::Attack, region(-1, -1, 1, 1), {0, 0}, {1.5, 1.0});
  in.self.heading = -2.0;
  in.ball.known = false;
  in.ball.lost_for = 0.5;
  const BehaviorDecision turning = decide(in);
  EXPECT_EQ(turning.action, ActionType::Seek);
  EXPECT_EQ(turning.command.velocity, Vector2d::Zero());
  EXPECT_DOUBLE_EQ(std::abs(turning.command.turn_rate), in.robot.max_turn_rate);
  EXPECT_FALSE(turning.command.heading.has_value());

  in.ball.lost_for = 2 * kPi / in.robot.max_turn_rate + 0.1;  // a full turn found nothing
  const BehaviorDecision going = decide(in);
  EXPECT_EQ(going.action, ActionType::Seek);
  EXPECT_GT(going.command.velocity.dot(Vector2d(1.5, 1.0)), 0);
  EXPECT_NE(going.command.turn_rate, 0);  // still looking while it goes
}

TEST(SeekTest, GoalkeeperLooksFromItsGoal) {
  BehaviorInput in =
      input(ir::Behavior::KeepGoal, region(-1, -0.5, -0.7, 0.5), {-2.7, 0.2}, {1.5, 1.0});
  in.ball.known = false;
  in.ball.lost_for = 10;
  const BehaviorDecision d = decide(in);
  EXPECT_EQ(d.action, ActionType::Seek);
  EXPECT_LT(d.target.x(), -2.5);  // it does not leave the goal to look
}

// --- Limits ----------------------------------------------------------------------------------

TEST(LimitsTest, EveryCommandIsWithinTheRobotsLimits) {
  Random random(11);
  const ir::Behavior all[] = {
      ir::Behavior::KeepGoal,  ir::Behavior::Defend,  ir::Behavior::Guard,
      ir::Behavior::Support,   ir::Behavior::Roam,    ir::Behavior::Attack,
      ir::Behavior::Intercept, ir::Behavior::Dribble, ir::Behavior::Advance};
  for (int trial = 0; trial < 5000; ++trial) {
    const Vector2d self(random.uniform(-3, 3), random.uniform(-2, 2));
    const Vector2d ball(random.uniform(-3.2, 3.2), random.uniform(-2.2, 2.2));
    BehaviorInput in = input(all[trial % 9], region(-1, -1, 1, 1), self, ball);
    in.self.heading = random.uniform(-kPi, kPi);
    in.ball.known = random.chance(0.8);
    in.ball.lost_for = random.uniform(0, 10);
    in.has_ball = (ball - self).norm() < 0.3;
    in.robot.max_speed = random.uniform(0.2, 2.0);
    in.robot.dribble_speed = in.robot.max_speed * 0.6;
    const BehaviorDecision d = decide(in);
    ASSERT_LE(d.command.velocity.norm(), in.robot.max_speed + 1e-12) << trial;
    ASSERT_LE(std::abs(d.command.turn_rate), in.robot.max_turn_rate + 1e-12) << trial;
    ASSERT_LE(d.command.kick_speed, in.robot.kick_speed) << trial;
    ASSERT_TRUE(d.command.velocity.allFinite()) << trial;
    if (d.command.heading) {
      ASSERT_TRUE(std::isfinite(*d.command.heading)) << trial;
    }
    if (d.command.kick) {
      ASSERT_GT(d.command.kick_direction.norm(), 0) << trial;
    }
  }
}

}  // namespace
}  // namespace huddle::sim::behavior
