// The behaviours driving the simulated robot and ball: a robot at the ball, acting on the true
// state (a perfect belief, so that only the behaviour and the physics are under test), has it,
// dribbles it, shoots, and the shot ends in their goal; on every profile.
#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "sim/behavior/behavior.h"
#include "sim/physics/physics_world.h"
#include "sim/physics/profile.h"

namespace huddle::sim::behavior {
namespace {

using Eigen::Vector2d;

// m beyond contact within which the world model says a robot has the ball (its control_margin
// default): the agent's has_ball, which the behaviour reads.
constexpr double kControlMargin = 0.1075;

struct Attempt {
  bool scored = false;              // the ball went into their goal (team 1 conceded)
  bool dribbled = false;            // some tick's action was Dribble
  bool kicked = false;              // the physics saw a kick
  double kicked_from = 0;           // m from their goal's centre when the first kick fired
  std::vector<ActionType> actions;  // each change of action, in order
};

// A lone home attacker (team 0, attacking +x) at `self` facing `heading` with the ball just in
// front of it, for at most `seconds` of play.
Attempt attempt(const physics::Profile& profile, const Vector2d& self, double heading,
                double seconds) {
  physics::PhysicsWorld world(profile);
  const RobotId id{kHome, 2};
  world.add_robot(id, Pose{self, heading});
  const double touch = profile.robot.radius + profile.ball.radius;
  world.place_ball(self + perception::direction(heading) * (touch + 0.005));
  const Vector2d goal(profile.field.length / 2, 0);

  Attempt out;
  ActionType previous = ActionType::Stand;
  const int steps = static_cast<int>(seconds / profile.step_seconds);
  for (int step = 0; step < steps && !out.scored; ++step) {
    const physics::RobotState robot = world.robot_state(id);
    const physics::BallState ball = world.ball_state();
    BehaviorInput in;
    in.number = id.number;
    in.behavior = ir::Behavior::Attack;
    in.region = {-1, -1, 1, 1};
    in.field = profile.field;
    in.ball_spec = profile.ball;
    in.robot = profile.robot;
    in.self = {robot.pose.position, robot.pose.heading};
    in.ball.known = true;
    in.ball.ever_known = true;
    in.ball.position = ball.position;
    in.ball.velocity = ball.velocity;
    in.has_ball = (ball.position - robot.pose.position).norm() <= touch + kControlMargin;
    in.previous_action = previous;
    const BehaviorDecision d = decide(in);
    if (out.actions.empty() || out.actions.back() != d.action) out.actions.push_back(d.action);
    out.dribbled = out.dribbled || d.action == ActionType::Dribble;
    previous = d.action;
    world.set_command(id, d.command);  // the home team's frame is the world's
    world.step();
    for (const physics::PhysicsEvent& e : world.poll_events()) {
      if (e.kind == physics::PhysicsEventKind::BallKicked && !out.kicked) {
        out.kicked = true;
        out.kicked_from = (world.robot_state(id).pose.position - goal).norm();
      }
      if (e.kind == physics::PhysicsEventKind::BallInGoal && e.goal_team == kAway) {
        out.scored = true;
      }
    }
  }
  return out;
}

class AtTheBallTest : public testing::TestWithParam<std::string_view> {
 protected:
  const physics::Profile& profile() const { return *physics::find_profile(GetParam()); }
};

TEST_P(AtTheBallTest, DribblesUpTheFieldShootsAndScores) {
  const physics::Profile& p = profile();
  // From our half, off the centre line: too far to shoot, so it dribbles first.
  const Attempt a = attempt(p, {-p.field.length / 4, p.field.width / 8}, 0.0, 60.0);
  EXPECT_TRUE(a.dribbled);
  EXPECT_TRUE(a.kicked);
  EXPECT_TRUE(a.scored);
  // Not dribbled into the net: the goal came from a shot taken within range.
  EXPECT_GT(a.kicked_from, p.robot.radius + p.ball.radius + 0.1);
  EXPECT_LE(a.kicked_from, shoot_range(p.robot, p.ball, p.field.length, {}) * 1.2 + 1e-9);
}

TEST_P(AtTheBallTest, ShootsFromAClearPositionAtLongRange) {
  const physics::Profile& p = profile();
  // Facing the goal, nothing in the way, at 90 % of the range: one kick, and it goes in.
  const double range = shoot_range(p.robot, p.ball, p.field.length, {});
  const Attempt a = attempt(p, {p.field.length / 2 - 0.9 * range, 0.1}, 0.0, 20.0);
  ASSERT_FALSE(a.actions.empty());
  EXPECT_EQ(a.actions.front(), ActionType::Shoot);
  EXPECT_TRUE(a.kicked);
  EXPECT_TRUE(a.scored);
}

// The world seen from the away team's frame: its goal at negative x, half a turn round.
Pose away_frame(const Pose& world_pose) {
  return {-world_pose.position, perception::wrap_angle(world_pose.heading + std::numbers::pi)};
}

// Our attacker (home, attacking +x) and their dribbling attacker (away) meet head on at the
// ball on the centre line, each deciding on the true state in its own frame. Returns the time,
// s, that both robots were at the ball at once (within duel_distance()), and whether either of
// them kicked it.
struct Duel {
  double total_together = 0;
  bool kicked = false;
};
Duel duel(const physics::Profile& profile, double seconds) {
  physics::PhysicsWorld world(profile);
  const RobotId ours{kHome, 2};
  const RobotId theirs{kAway, 2};
  const double touch = profile.robot.radius + profile.ball.radius;
  world.add_robot(ours, Pose{{-touch - 0.005, 0.02}, 0.0});
  world.add_robot(theirs, Pose{{touch + 0.005, 0.0}, std::numbers::pi});
  world.place_ball({0, 0});
  const double reach = duel_distance(profile.robot, profile.ball, {});

  Duel out;
  ActionType previous[2] = {ActionType::Stand, ActionType::Stand};
  const int steps = static_cast<int>(seconds / profile.step_seconds);
  for (int step = 0; step < steps; ++step) {
    const physics::BallState ball = world.ball_state();
    const physics::RobotState robot[2] = {world.robot_state(ours), world.robot_state(theirs)};
    for (int side = 0; side < 2; ++side) {
      const bool away = side == 1;
      const auto frame = [&](const Pose& p) { return away ? away_frame(p) : p; };
      const Pose self = frame(robot[side].pose);
      const Pose other = frame(robot[1 - side].pose);
      const Vector2d ball_here = away ? Vector2d(-ball.position) : ball.position;
      BehaviorInput in;
      in.number = 2;
      in.behavior = away ? ir::Behavior::Dribble : ir::Behavior::Attack;
      in.region = {-1, -1, 1, 1};
      in.field = profile.field;
      in.ball_spec = profile.ball;
      in.robot = profile.robot;
      in.self = self;
      in.ball.known = true;
      in.ball.ever_known = true;
      in.ball.position = ball_here;
      in.ball.velocity = away ? Vector2d(-ball.velocity) : ball.velocity;
      in.has_ball = (ball_here - self.position).norm() <= touch + kControlMargin;
      const std::vector<Vector2d> opponents{other.position};
      in.opponents = opponents;
      in.previous_action = previous[side];
      BehaviorDecision d = decide(in);
      previous[side] = d.action;
      if (away) {
        d.command.velocity = -d.command.velocity;
        d.command.kick_direction = -d.command.kick_direction;
        if (d.command.heading) {
          *d.command.heading = perception::wrap_angle(*d.command.heading + std::numbers::pi);
        }
      }
      world.set_command(side == 0 ? ours : theirs, d.command);
    }
    world.step();
    for (const physics::PhysicsEvent& e : world.poll_events()) {
      if (e.kind == physics::PhysicsEventKind::BallKicked) out.kicked = true;
    }
    const physics::BallState after = world.ball_state();
    const bool both_at_ball =
        (world.robot_state(ours).pose.position - after.position).norm() <= reach &&
        (world.robot_state(theirs).pose.position - after.position).norm() <= reach;
    if (both_at_ball) out.total_together += profile.step_seconds;
  }
  return out;
}

// Two robots dribbling into each other push the ball between them for as long as the match
// lasts (the 0-0 draws of every legged match); in a duel the robot with the ball kicks it past
// the opponent instead, so that the two are seldom both at the ball.
TEST_P(AtTheBallTest, ADuelAtTheBallIsBrokenByAKickPastTheOpponent) {
  const Duel d = duel(profile(), 30.0);
  EXPECT_TRUE(d.kicked);
  EXPECT_LT(d.total_together, 3.0);  // under a tenth of the time
}

INSTANTIATE_TEST_SUITE_P(EveryProfile, AtTheBallTest, testing::ValuesIn(physics::profile_names()),
                         [](const testing::TestParamInfo<std::string_view>& param) {
                           return std::string(param.param);
                         });

}  // namespace
}  // namespace huddle::sim::behavior
