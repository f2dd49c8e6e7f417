#include "sim/behavior/behavior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace huddle::sim::behavior {
namespace {

using Eigen::Vector2d;
using perception::Pose;
using perception::wrap_angle;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The legged field's length, which the positioning offsets of BehaviorParams are given for.
constexpr double kReferenceLength = 6.0;
// m between two robots' surfaces that a positioning robot leaves to a teammate standing there:
// about the robots' localisation error, which is alike on both profiles (0.1-0.15 m), so a
// figure of its own rather than a share of the robot's size.
constexpr double kSpacing = 0.1;
// m, a robot stands this far in front of a line it guards, so that it is wholly inside the field.
constexpr double kLineGap = 0.05;

Vector2d our_goal(const physics::FieldSpec& field) { return {-field.length / 2, 0}; }
Vector2d their_goal(const physics::FieldSpec& field) { return {field.length / 2, 0}; }

double bearing(const Vector2d& from, const Vector2d& to) {
  const Vector2d d = to - from;
  return std::atan2(d.y(), d.x());
}

// How far `d` (an offset from a point) lies beside the line through that point along the unit
// vector `line`.
double beside_line(const Vector2d& d, const Vector2d& line) {
  return std::abs(d.x() * line.y() - d.y() * line.x());
}

Vector2d unit_or(const Vector2d& v, const Vector2d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vector2d(v / n) : fallback;
}

// Spaan et al.'s time to the ball, as world::time_to_reach computes it (straight line at full
// speed plus turning to face the target), so that every robot estimates everyone's time alike.
double time_to_reach(const Pose& pose, const Vector2d& target, const physics::RobotSpec& robot) {
  if (!(robot.max_speed > 0) || !(robot.max_turn_rate > 0)) return kInfinity;
  const Vector2d offset = target - pose.position;
  const double distance = offset.norm();
  const double turn =
      distance > 1e-3 ? std::abs(wrap_angle(bearing(pose.position, target) - pose.heading)) : 0.0;
  return distance / robot.max_speed + turn / robot.max_turn_rate;
}

Vector2d inside_field(const Vector2d& p, const physics::FieldSpec& field, double radius) {
  const Vector2d half(std::max(0.0, field.length / 2 - radius),
                      std::max(0.0, field.width / 2 - radius));
  return p.cwiseMax(-half).cwiseMin(half);
}

// Where a robot of `radius` can stand at all: inside the outer walls, `margin` beyond the lines.
Vector2d inside_walls(const Vector2d& p, const physics::FieldSpec& field, double radius) {
  const Vector2d half(std::max(0.0, field.length / 2 + field.margin - radius),
                      std::max(0.0, field.width / 2 + field.margin - radius));
  return p.cwiseMax(-half).cwiseMin(half);
}

// Whether `p` is in our goal area widened by `margin` at its front and sides.
bool in_our_goal_area(const Vector2d& p, const physics::FieldSpec& field, double margin = 0) {
  return p.x() < -field.length / 2 + field.goal_area_depth + margin &&
         std::abs(p.y()) < field.goal_area_width / 2 + margin;
}

// A field player's position moved out of our goal area, where only the goalkeeper may stand (the
// illegal-defender rule), to the nearer of its front and side edges.
Vector2d outside_goal_area(Vector2d p, const physics::FieldSpec& field, double radius) {
  const double front = -field.length / 2 + field.goal_area_depth + radius;
  const double side = field.goal_area_width / 2 + radius;
  if (p.x() < front && std::abs(p.y()) < side) {
    if (front - p.x() <= side - std::abs(p.y())) {
      p.x() = front;
    } else {
      p.y() = p.y() < 0 ? -side : side;
    }
  }
  return p;
}

// `p` moved to at least `clearance` from the ball, along the line from the ball (towards our goal
// when `p` is on the ball).
Vector2d keep_clear(const Vector2d& p, const Vector2d& ball, double clearance,
                    const physics::FieldSpec& field) {
  const Vector2d offset = p - ball;
  if (offset.norm() >= clearance) return p;
  return ball + unit_or(offset, unit_or(our_goal(field) - ball, -Vector2d::UnitX())) * clearance;
}

// A position moved off the teammates standing on it: out to two radii plus kSpacing from each,
// in the teammates' order (reports first, by number, then sightings).
Vector2d spaced(Vector2d p, std::span<const TeammateInfo> teammates, double radius) {
  const double gap = 2 * radius + kSpacing;
  for (const TeammateInfo& mate : teammates) {
    const Vector2d offset = p - mate.position;
    if (offset.norm() < gap) p = mate.position + unit_or(offset, Vector2d::UnitY()) * gap;
  }
  return p;
}

// Goes to `target` (m) as fast as the robot can and still stop there: the speed from which its
// acceleration limit brakes it to rest within the distance left.
Vector2d drive_to(const Vector2d& from, const Vector2d& target, double max_speed,
                  const physics::RobotSpec& robot, double tolerance) {
  const Vector2d offset = target - from;
  const double distance = offset.norm();
  if (distance <= tolerance) return Vector2d::Zero();
  const double speed =
      std::min({max_speed, robot.max_speed, std::sqrt(2 * robot.max_acceleration * distance)});
  return offset / distance * speed;
}

double scale(const physics::FieldSpec& field) { return field.length / kReferenceLength; }

// The ball's distance from the robot's centre at which the two touch.
double contact(const BehaviorInput& in) { return in.robot.radius + in.ball_spec.radius; }

// m beyond contact: how far behind the ball a chasing robot lines up before it goes in (a
// robot's radius: room to turn square to the ball), and how far from it a robot going round it
// keeps (the ball's width more: it passes the ball without brushing it).
double staging(const BehaviorInput& in) { return in.robot.radius; }
double detour(const BehaviorInput& in) { return in.robot.radius + in.ball_spec.radius; }

// Whether the ball is under the robot's control: it has it, and the ball is in the cone in front
// of it where a kick or dribble reaches it.
bool controls_ball(const BehaviorInput& in) {
  if (!in.has_ball || !in.ball.known) return false;
  const Vector2d to_ball = in.ball.position - in.self.position;
  const double gap = to_ball.norm() - contact(in);
  const double off_heading =
      std::abs(wrap_angle(bearing(in.self.position, in.ball.position) - in.self.heading));
  // Twice the reach: the belief of the ball's distance is a few centimetres off.
  return gap <= 2 * std::max(in.robot.dribble_distance, in.robot.kick_reach) &&
         off_heading <= in.robot.kick_half_angle;
}

// The points across their goal mouth's shooting window (half-width `window`) that a shot may
// aim at: kAimPoints of them, evenly from one side to the other.
constexpr int kAimPoints = 9;
double aim_point_y(double window, int i) { return window * (2.0 * i / (kAimPoints - 1) - 1); }

// Whether a field player's centre at `p` would be in our goal area: the area widened by the
// robot's radius, out of which outside_goal_area() moves every field player's target.
bool in_keepers_zone(const Vector2d& p, const BehaviorInput& in) {
  return in_our_goal_area(p, in.field, in.robot.radius);
}

// Whether the ball is the goalkeeper's alone: so deep in or near our goal area that a field
// player cannot even stand level with it.
bool keepers_ball(const BehaviorInput& in) { return in_keepers_zone(in.ball.position, in); }

// The unit vector a robot taking the ball pushes it along: towards the centre of their goal; for
// a field player that would have to line up inside the keeper's zone for that, along the area's
// edge (out to the touchline in front of it, up the field beside it), since the goal-area rule
// would keep moving its target back level with the ball.
Vector2d upfield(const BehaviorInput& in) {
  const Vector2d ball = in.ball.position;
  const Vector2d forward = unit_or(their_goal(in.field) - ball, Vector2d::UnitX());
  if (in.behavior == ir::Behavior::KeepGoal ||
      !in_keepers_zone(ball - forward * (contact(in) + staging(in)), in)) {
    return forward;
  }
  const bool in_front = ball.x() >= -in.field.length / 2 + in.field.goal_area_depth;
  return in_front ? Vector2d(0, ball.y() < 0 ? -1.0 : 1.0) : Vector2d::UnitX();
}

BehaviorDecision hold_or_move(const BehaviorInput& in, const BehaviorParams& params,
                              const Vector2d& target) {
  BehaviorDecision out;
  out.target = target;
  out.command.velocity =
      drive_to(in.self.position, target, in.robot.max_speed, in.robot, params.arrive_tolerance);
  const double face = in.ball.known ? bearing(in.self.position, in.ball.position)
                                    : bearing(in.self.position, target);
  out.command.heading = wrap_angle(face);
  const bool there = (target - in.self.position).norm() <= params.arrive_tolerance;
  const bool facing = std::abs(wrap_angle(face - in.self.heading)) <= params.face_tolerance;
  out.action = !there ? ActionType::Move : (facing ? ActionType::Move : ActionType::Turn);
  return out;
}

// keep_goal's place. A ball coming at our goal (rolling towards our goal line and crossing it
// within the mouth, or a robot's radius past a post) is met where its path crosses the line the
// keeper stands on, so a straight shot hits the keeper. Otherwise the keeper stands on the line
// from the centre of our goal to the ball, half a goal mouth out from the goal line, where its
// body covers the most of the mouth as the ball sees it; never behind its line (a radius
// and a gap in front of the goal line) and never wider than the mouth.
Vector2d keeper_position(const BehaviorInput& in, const Box& region) {
  const physics::FieldSpec& f = in.field;
  const double half_mouth = std::max(0.0, f.goal_width / 2 - in.robot.radius / 2);
  const double line = -f.length / 2 + in.robot.radius + kLineGap;
  const Vector2d goal = our_goal(f);
  const Vector2d ball = in.ball.position;
  const Vector2d v = in.ball.velocity;
  // A ball slower than this would stop before it mattered: a tenth of a kick.
  const double shot_speed = 0.1 * in.robot.kick_speed;
  if (v.x() < 0 && v.norm() > shot_speed) {
    const double stand_x = std::max(line, std::min(in.self.position.x(), ball.x()));
    const double at_stand = ball.y() + v.y() * (stand_x - ball.x()) / v.x();
    const double at_line = ball.y() + v.y() * (goal.x() - ball.x()) / v.x();
    if (std::abs(at_line) <= f.goal_width / 2 + in.robot.radius) {
      return region.clamp(Vector2d(stand_x, std::clamp(at_stand, -half_mouth, half_mouth)));
    }
  }
  const Vector2d towards = unit_or(ball - goal, Vector2d::UnitX());
  Vector2d p = goal + towards * (f.goal_width / 2);
  p.x() = std::max(p.x(), line);
  p.y() = std::clamp(p.y(), -half_mouth, half_mouth);
  return region.clamp(p);
}

// guard's place: just outside our goal area on the line from the goal to the ball.
Vector2d guard_position(const BehaviorInput& in) {
  const physics::FieldSpec& f = in.field;
  const Vector2d goal = our_goal(f);
  const Vector2d towards = unit_or(in.ball.position - goal, Vector2d::UnitX());
  // A robot's radius further out than the area's edge: pushed about by attackers, it must not
  // end up inside (the illegal-defender rule).
  return goal + towards * (f.goal_area_depth + 2 * in.robot.radius + kLineGap);
}

// The role-dependent objective (McMillen & Veloso §3.3): where a robot that is not chasing
// stands, before it is fitted into its region and kept off the ball, our goal area and its
// teammates.
Vector2d objective(const BehaviorInput& in, const BehaviorParams& params, const Box& region) {
  const physics::FieldSpec& f = in.field;
  const Vector2d ball = in.ball.position;
  const double s = scale(f);
  switch (in.behavior) {
    case ir::Behavior::KeepGoal:
      return keeper_position(in, region);
    case ir::Behavior::Defend: {
      const Vector2d goal = our_goal(f);
      return goal + (ball - goal) * params.defend_fraction;
    }
    case ir::Behavior::Guard:
      return guard_position(in);
    case ir::Behavior::Support: {
      // Beside the ball on the robot's own side of it, so that it never crosses the ball's path.
      const double side = in.self.position.y() >= ball.y() ? 1.0 : -1.0;
      return ball + Vector2d(-params.support_behind * s, side * params.support_beside * s);
    }
    case ir::Behavior::Roam: {
      const Vector2d ahead =
          inside_field(ball + in.ball.velocity * params.roam_horizon, f, in.ball_spec.radius);
      const Vector2d centre = (region.min + region.max) / 2;
      return ahead + (centre - ahead) / 3;
    }
    case ir::Behavior::Attack:
      return {ball.x() + params.attack_ahead * s, ball.y() / 2};
    case ir::Behavior::Intercept:
    case ir::Behavior::Dribble:
      return region.clamp(ball);
    case ir::Behavior::Advance: {
      // Level with the attack's lead, on the far side of the field from the ball (the robot's
      // own side of it, so that a ball near the centre line does not swap it from wing to wing).
      const double side = in.self.position.y() >= ball.y() ? 1.0 : -1.0;
      return {ball.x() + params.attack_ahead * s, side * f.width / 4};
    }
  }
  return region.clamp(ball);
}

Vector2d position_for(const BehaviorInput& in, const BehaviorParams& params, const Box& region) {
  Vector2d p = region.clamp(objective(in, params, region));
  if (in.behavior == ir::Behavior::KeepGoal) return inside_field(p, in.field, in.robot.radius);
  p = keep_clear(p, in.ball.position, clearance_distance(in.robot, params), in.field);
  p = spaced(p, in.teammates, in.robot.radius);
  p = outside_goal_area(p, in.field, in.robot.radius);
  return inside_field(p, in.field, in.robot.radius);
}

// Going for the ball from behind it, so that the robot ends up with the ball in front and their
// goal ahead: straight in when it is lined up behind the ball, round the ball when it is on the
// wrong side, to the staging point behind it otherwise. It faces the ball throughout (the
// camera's narrow cone keeps it in sight) and arms the dribbler for the last stretch.
BehaviorDecision chase(const BehaviorInput& in) {
  BehaviorDecision out;
  out.action = ActionType::Chase;
  const Vector2d ball = in.ball.position;
  const Vector2d self = in.self.position;
  const Vector2d forward = upfield(in);
  const Vector2d across(-forward.y(), forward.x());
  const Vector2d offset = self - ball;
  const double along = offset.dot(forward);  // < 0: behind the ball
  const double lateral = offset.dot(across);
  const double touch = contact(in);

  Vector2d target;
  double speed = in.robot.max_speed;
  if (along < -0.5 * touch && std::abs(lateral) <= 0.5 * touch) {
    // Lined up: onto the ball, slowly enough for the dribbler to catch it rather than bump it.
    target = ball - forward * (touch - in.robot.dribble_distance / 2);
    if (offset.norm() < touch + staging(in) + in.robot.dribble_distance) {
      speed = in.robot.dribble_speed;
      out.command.dribble = true;
    }
  } else if (along > -touch && std::abs(lateral) < touch + detour(in)) {
    // On the ball's wrong side: round it, on the robot's own side of it.
    const double side = lateral >= 0 ? 1.0 : -1.0;
    target = ball + across * (side * (touch + detour(in))) - forward * touch;
  } else {
    target = ball - forward * (touch + staging(in));
  }
  target = inside_walls(target, in.field, in.robot.radius);
  // Only the goalkeeper may stand in our goal area: the others go for the ball from outside it.
  if (in.behavior != ir::Behavior::KeepGoal) {
    target = outside_goal_area(target, in.field, in.robot.radius);
  }
  out.target = target;
  out.command.velocity = drive_to(self, target, speed, in.robot, 0.0);
  out.command.heading = wrap_angle(bearing(self, ball));
  return out;
}

// The way from the robot to `goal`: straight, or past the side of the nearest opponent standing
// in the corridor within three robot diameters.
Vector2d dribble_aim(const BehaviorInput& in, const Vector2d& goal) {
  const Vector2d self = in.self.position;
  const Vector2d forward = unit_or(goal - self, Vector2d::UnitX());
  const Vector2d across(-forward.y(), forward.x());
  const double lookahead = 3 * (in.robot.radius * 2);
  const double corridor = 2 * in.robot.radius;
  double nearest = kInfinity;
  double blocker_side = 0;
  for (const Vector2d& opponent : in.opponents) {
    const Vector2d d = opponent - self;
    const double ahead = d.dot(forward);
    const double beside = d.dot(across);
    if (ahead > 0 && ahead < lookahead && std::abs(beside) < corridor && ahead < nearest) {
      nearest = ahead;
      blocker_side = beside >= 0 ? 1.0 : -1.0;
    }
  }
  if (nearest == kInfinity) return goal;
  // Past the opponent on its other side, a robot's width clear of it.
  return self + forward * nearest - across * (blocker_side * 2 * corridor);
}

// The goalkeeper as a robot with the ball sees it: the opponent nearest their goal inside their
// goal area, if it has seen one there.
std::optional<Vector2d> their_keeper(const BehaviorInput& in) {
  const physics::FieldSpec& f = in.field;
  std::optional<Vector2d> keeper;
  for (const Vector2d& opponent : in.opponents) {
    const bool in_area = opponent.x() > f.length / 2 - f.goal_area_depth &&
                         std::abs(opponent.y()) < f.goal_area_width / 2;
    if (in_area && (!keeper || opponent.x() > keeper->x())) keeper = opponent;
  }
  return keeper;
}

// m a ball rolls while it slows from `v0` to `v1` m/s: dv/dt = -a - k v (rolling deceleration
// a, damping k), so it covers (v0 - v1) / k - (a / k) t in t = ln((v0 + a/k) / (v1 + a/k)) / k;
// without damping (v0² - v1²) / (2a); with neither it would roll on for ever.
double roll_distance(double v0, double v1, const physics::BallSpec& ball) {
  const double a = std::max(0.0, ball.rolling_deceleration);
  const double k = std::max(0.0, ball.linear_damping);
  if (k > 1e-9) {
    const double t = std::log((v0 + a / k) / (v1 + a / k)) / k;
    return (v0 - v1) / k - a / k * t;
  }
  if (a > 0) return (v0 * v0 - v1 * v1) / (2 * a);
  return kInfinity;
}

// Whether an opponent contests the ball in front of the robot: within duel_distance() of the
// ball and on the far side of the robot's centre (one behind it does not stop a dribble).
bool in_duel(const BehaviorInput& in, const BehaviorParams& params, const Vector2d& facing) {
  const double reach = duel_distance(in.robot, in.ball_spec, params);
  for (const Vector2d& opponent : in.opponents) {
    if ((opponent - in.ball.position).norm() <= reach &&
        (opponent - in.self.position).dot(facing) > 0) {
      return true;
    }
  }
  return false;
}

struct Kick {
  Vector2d direction = Vector2d::UnitX();  // unit, team frame
  double speed = 0;                        // m/s
  Vector2d target = Vector2d::Zero();      // where it is meant to go
};

// rad off the robot's heading within which a kick fires wherever in the kick cone the ball is:
// the physics takes a kick that sends the ball away from the robot (under 90 degrees off the
// line from it to the ball), and that line is within kick_half_angle of the heading.
double side_kick_angle(const physics::RobotSpec& robot) {
  return std::max(0.0, std::numbers::pi / 2 - robot.kick_half_angle);
}

// The kick out of a duel (see decide() in behavior.h): every direction is within
// side_kick_angle() of the robot's heading (the line to the ball is only believed, and a kick
// the physics refuses would leave the robots pushing) and passes every seen opponent by a
// robot's radius and the ball's, but for an opponent at the ball, which it may graze (its
// centre beside the line by a robot's radius): there is no other way past an opponent standing
// on the ball. In order: a shot at the goal mouth's window when in range, the one nearest the
// heading; a pass to the reported teammate (not the goalkeeper) furthest up the field, beyond
// clearance_distance() and within range, that would stop a robot's radius past it (so it comes
// slowly enough to be trapped); a poke at twice the trap speed (the opponent's dribbler cannot
// hold it), of the directions at quarter steps of the angle, the one that gains most ground up
// the field and none backwards.
std::optional<Kick> duel_kick(const BehaviorInput& in, const BehaviorParams& params, double window,
                              double range) {
  const Vector2d ball = in.ball.position;
  const Vector2d heading = perception::direction(in.self.heading);
  const double side_kick = side_kick_angle(in.robot);
  const auto kickable = [&](const Vector2d& direction) {
    return direction.dot(heading) >= std::cos(side_kick);
  };
  const double gap = contact(in);
  const double at_ball = duel_distance(in.robot, in.ball_spec, params);
  const auto open = [&](const Vector2d& direction, double length) {
    for (const Vector2d& opponent : in.opponents) {
      const Vector2d d = opponent - ball;
      const double ahead = d.dot(direction);
      const double clear = d.norm() <= at_ball ? in.robot.radius : gap;
      if (ahead > 0 && ahead < length + gap && beside_line(d, direction) < clear) return false;
    }
    return true;
  };
  const Vector2d goal = their_goal(in.field);

  std::optional<Kick> best;
  if ((goal - ball).norm() <= range) {
    for (int i = 0; i < kAimPoints; ++i) {
      const Vector2d point(goal.x(), aim_point_y(window, i));
      const Vector2d direction = unit_or(point - ball, Vector2d::UnitX());
      if (!kickable(direction) || !open(direction, (point - ball).norm())) continue;
      if (!best || direction.dot(heading) > best->direction.dot(heading)) {
        best = Kick{direction, in.robot.kick_speed, point};
      }
    }
    if (best) return best;
  }

  const double clearance = clearance_distance(in.robot, params);
  for (const TeammateInfo& mate : in.teammates) {
    if (!mate.reported || mate.behavior == ir::Behavior::KeepGoal) continue;
    const double distance = (mate.position - ball).norm();
    if (distance < clearance || distance > range) continue;
    const Vector2d direction = unit_or(mate.position - ball, heading);
    if (!kickable(direction) || !open(direction, distance)) continue;
    if (!best || mate.position.x() > best->target.x()) {
      const double speed = kick_speed_for_roll(in.robot, in.ball_spec, distance + in.robot.radius);
      best = Kick{direction, speed, mate.position};
    }
  }
  if (best) return best;

  const double speed = std::min(in.robot.kick_speed, 2 * in.robot.trap_speed());
  const double roll = roll_distance(speed, 0, in.ball_spec);
  constexpr int kSteps = 4;  // each side of the heading
  for (int i = -kSteps; i <= kSteps; ++i) {
    const Vector2d direction = perception::direction(in.self.heading + side_kick * i / kSteps);
    if (direction.x() < 0 || !open(direction, roll)) continue;
    if (!best || direction.x() > best->direction.x()) {
      best = Kick{direction, speed, ball + direction * roll};
    }
  }
  return best;
}

// Whether a robot with the ball in our half, an opponent at the ball, kicks it up the field
// instead of dribbling: at dribble speed it would be caught with the ball in front of our goal,
// while a kick sends the ball past the press to where the forwards wait. The play-based roles
// that fetch the ball from our half do this (defend, support, roam; the dribble behaviour's
// robot, which only ever dribbles, does not). It kicks only when facing up the field (within
// 60 degrees of straight) with no opponent in the way over the first three robot diameters.
bool clears_under_pressure(const BehaviorInput& in, const BehaviorParams& params,
                           const Vector2d& facing) {
  const bool clearing_role = in.behavior == ir::Behavior::Defend ||
                             in.behavior == ir::Behavior::Support ||
                             in.behavior == ir::Behavior::Roam;
  if (!clearing_role || in.self.position.x() >= 0 || facing.x() < 0.5) return false;
  const double press = clearance_distance(in.robot, params);
  const double gap = in.robot.radius + in.ball_spec.radius;
  const double lookahead = 3 * (2 * in.robot.radius);
  bool pressed = false;
  for (const Vector2d& opponent : in.opponents) {
    if ((opponent - in.ball.position).norm() <= press) pressed = true;
    const Vector2d d = opponent - in.self.position;
    const double ahead = d.dot(facing);
    if (ahead > 0 && ahead < lookahead && beside_line(d, facing) < gap) return false;
  }
  return pressed;
}

// Shoot: the kick, the robot holding its heading and creeping forward, so that a ball a little
// out of reach comes into it and the kick fires.
BehaviorDecision kick(const BehaviorInput& in, const Kick& k) {
  BehaviorDecision out;
  out.action = ActionType::Shoot;
  out.command.dribble = true;
  out.command.kick = true;
  out.command.kick_direction = k.direction;
  out.command.kick_speed = k.speed;
  out.command.heading = wrap_angle(in.self.heading);
  out.command.velocity = perception::direction(in.self.heading) * (in.robot.dribble_speed / 2);
  out.target = k.target;
  return out;
}

BehaviorDecision with_ball(const BehaviorInput& in, const BehaviorParams& params) {
  BehaviorDecision out;
  const physics::FieldSpec& f = in.field;
  const Vector2d self = in.self.position;
  const Vector2d goal = their_goal(f);
  out.command.dribble = true;

  // Where along their goal line a shot may cross: within shoot_aim of the mouth, and a robot's
  // radius plus the ball's clear of the goalkeeper; aimed at the wider side of the keeper. A kick
  // fires only at a step when the ball is within reach, so a robot that began to shoot keeps
  // shooting while the shot stays on target by the looser measure of the whole mouth (its pose
  // estimate wobbles by more than the window is wide).
  const bool shooting = in.previous_action == ActionType::Shoot;
  const double mouth = f.goal_width / 2 - in.ball_spec.radius;
  const double half_mouth = shooting ? mouth : params.shoot_aim * mouth;
  const std::optional<Vector2d> keeper = their_keeper(in);
  const double keeper_gap = in.robot.radius + in.ball_spec.radius;
  const double window = params.shoot_aim * mouth;
  double aim_y = 0;
  if (keeper) {
    const double side = keeper->y() > 0 || (keeper->y() == 0 && self.y() < 0) ? -1.0 : 1.0;
    aim_y = side * (std::abs(keeper->y()) + window) / 2;
    if (std::abs(aim_y - keeper->y()) < keeper_gap) aim_y = side * window;
  }
  const Vector2d facing = perception::direction(in.self.heading);
  const double to_line = goal.x() - self.x();
  const double crossing =
      facing.x() > 0.2 ? self.y() + facing.y() * to_line / facing.x() : kInfinity;
  // An open line: of the points across the window whose line from the robot passes every seen
  // opponent (keeper, defenders) by a robot's radius and the ball's, the one nearest the current
  // heading's crossing, so that the robot turns least and does not swing from side to side. With
  // one in range the robot turns to it and shoots; without, it keeps the keeper's open side.
  bool open = false;
  for (int i = 0; i < kAimPoints; ++i) {
    const double y = aim_point_y(window, i);
    const Vector2d line = unit_or(Vector2d(goal.x(), y) - self, Vector2d::UnitX());
    bool clear = true;
    for (const Vector2d& opponent : in.opponents) {
      const Vector2d d = opponent - self;
      if (d.dot(line) > 0 && opponent.x() < goal.x() && beside_line(d, line) < keeper_gap) {
        clear = false;
      }
    }
    if (clear && (!open || std::abs(y - crossing) < std::abs(aim_y - crossing))) {
      aim_y = y;
      open = true;
    }
  }
  const double range =
      shoot_range(in.robot, in.ball_spec, f.length, params) * (shooting ? 1.2 : 1.0);
  const bool in_range = (goal - self).norm() <= range;
  const double gap = shooting ? in.robot.radius : keeper_gap;
  bool on_target =
      std::abs(crossing) <= half_mouth && (!keeper || std::abs(crossing - keeper->y()) >= gap);
  // No opponent between the ball and the goal line along the shot: it would only block it.
  for (const Vector2d& opponent : in.opponents) {
    const Vector2d d = opponent - self;
    const double ahead = d.dot(facing);
    if (ahead > 0 && opponent.x() < goal.x() && beside_line(d, facing) < gap) on_target = false;
  }
  // keep_goal clears the ball (a kick up the field) rather than dribbling out of its area; so
  // does a pressed defender or supporter in our half (clears_under_pressure()).
  const bool clear = (in.behavior == ir::Behavior::KeepGoal && facing.x() > 0.2) ||
                     clears_under_pressure(in, params, facing);
  if ((in_range && on_target) || clear) {
    return kick(in, Kick{facing, in.robot.kick_speed, Vector2d(goal.x(), crossing)});
  }
  if (in.behavior != ir::Behavior::KeepGoal && in_duel(in, params, facing)) {
    if (const std::optional<Kick> out_of_duel = duel_kick(in, params, window, range)) {
      return kick(in, *out_of_duel);
    }
  }
  out.action = ActionType::Dribble;
  // With an open line in range, straight at it (turning on the spot with the ball); otherwise
  // on towards the goal, round an opponent in the way.
  const Vector2d window_aim(goal.x(), aim_y);
  const Vector2d aim =
      in_range && open ? window_aim : dribble_aim(in, in_range ? window_aim : goal);
  out.target = aim;
  const double heading = bearing(self, aim);
  out.command.heading = wrap_angle(heading);
  // Forward only as far as the robot faces the way: turning with the ball first, walking after.
  const double error = std::abs(wrap_angle(heading - in.self.heading));
  const double speed =
      in.robot.dribble_speed * std::max(0.0, std::cos(std::min(error * 2, std::numbers::pi / 2)));
  out.command.velocity = facing * speed;
  return out;
}

// Seek (Spaan et al.'s "seek ball"): one full turn on the spot, then to where the ball was last
// believed (the centre spot if it never was), turning as it goes; keep_goal and guard look from
// their home position instead, so that a lost ball never draws them off the goal.
BehaviorDecision seek(const BehaviorInput& in, const BehaviorParams& params, const Box& region) {
  BehaviorDecision out;
  out.action = ActionType::Seek;
  const Vector2d last = in.ball.ever_known ? in.ball.position : Vector2d::Zero();
  Vector2d target = last;
  if (in.behavior == ir::Behavior::KeepGoal) {
    target = region.clamp(Vector2d(-in.field.length / 2 + in.robot.radius + kLineGap, 0));
  } else if (in.behavior == ir::Behavior::Guard) {
    target =
        our_goal(in.field) + Vector2d(in.field.goal_area_depth + in.robot.radius + kLineGap, 0);
  } else {
    target = outside_goal_area(inside_field(target, in.field, in.robot.radius), in.field,
                               in.robot.radius);
  }
  // Towards the side where the ball was last believed to be.
  const double side =
      wrap_angle(bearing(in.self.position, last) - in.self.heading) >= 0 ? 1.0 : -1.0;
  out.command.turn_rate = side * in.robot.max_turn_rate;
  const double full_turn = 2 * std::numbers::pi / in.robot.max_turn_rate;
  const bool turning_only = in.ball.lost_for < full_turn;
  out.target = turning_only ? in.self.position : target;
  if (!turning_only) {
    out.command.velocity =
        drive_to(in.self.position, target, in.robot.max_speed, in.robot, params.arrive_tolerance);
  }
  return out;
}

// A field player that finds itself in our goal area leaves it first, by the nearest edge,
// whatever else it is doing (three seconds there is a penalty; being pushed in happens).
BehaviorDecision out_of_goal_area(BehaviorDecision out, const BehaviorInput& in) {
  if (in.behavior == ir::Behavior::KeepGoal || !in_our_goal_area(in.self.position, in.field)) {
    return out;
  }
  const Vector2d exit = outside_goal_area(in.self.position, in.field, in.robot.radius + kLineGap);
  out.command.velocity = drive_to(in.self.position, exit, in.robot.max_speed, in.robot, 0.0);
  out.command.dribble = false;
  out.target = exit;
  return out;
}

}  // namespace

double region_margin(const physics::RobotSpec& robot, const BehaviorParams& params) {
  return params.region_hysteresis * robot.radius;
}

double contest_distance(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                        const BehaviorParams& params) {
  return robot.radius + ball.radius + params.contest_radius * 2 * robot.radius;
}

double clearance_distance(const physics::RobotSpec& robot, const BehaviorParams& params) {
  return params.clearance * 2 * robot.radius;
}

double shoot_range(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                   double field_length, const BehaviorParams& params) {
  const double v0 = std::max(0.0, robot.kick_speed);
  const double v1 = v0 * (1 - std::clamp(params.shot_pace_lost, 0.0, 1.0));
  return std::min(roll_distance(v0, v1, ball), field_length);
}

double duel_distance(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                     const BehaviorParams& params) {
  return robot.radius + ball.radius + params.duel_reach * robot.radius;
}

double kick_speed_for_roll(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                           double distance) {
  // The roll grows with the kick's speed: bisect, a fixed number of halvings (deterministic).
  double low = 0;
  double high = std::max(0.0, robot.kick_speed);
  if (roll_distance(high, 0, ball) <= distance) return high;
  for (int i = 0; i < 40; ++i) {
    const double mid = (low + high) / 2;
    (roll_distance(mid, 0, ball) < distance ? low : high) = mid;
  }
  return high;
}

Box region_box(const ir::Region& region, const physics::FieldSpec& field) {
  const double hx = field.length / 2;
  const double hy = field.width / 2;
  return Box{Vector2d(region.x0 * hx, region.y0 * hy), Vector2d(region.x1 * hx, region.y1 * hy)};
}

bool wants_ball(ir::Behavior behavior, const ir::Region& region, const Vector2d& ball,
                const physics::FieldSpec& field, const physics::RobotSpec& robot, bool chasing,
                const BehaviorParams& params) {
  if (behavior == ir::Behavior::Advance) return false;
  const Box box = region_box(region, field);
  const double margin = chasing ? region_margin(robot, params) : 0.0;
  if (!box.contains(ball, margin)) return false;
  if (behavior == ir::Behavior::Guard) {
    // "Engage only a ball deep in its region": the half of it nearer our goal.
    return ball.x() <= (box.min.x() + box.max.x()) / 2 + margin;
  }
  return true;
}

bool yields_to_teammate(const BehaviorInput& in, const BehaviorParams& params) {
  if (in.has_ball || !in.ball.known) return false;
  // The field players leave the goalkeeper its own ball (decide()).
  if (in.behavior == ir::Behavior::KeepGoal && keepers_ball(in)) return false;
  const Vector2d ball = in.ball.position;
  const double own_key = time_to_reach(in.self, ball, in.robot) -
                         (goes_for_ball(in.previous_action) ? params.chase_margin : 0.0);
  for (const TeammateInfo& mate : in.teammates) {
    if (mate.reported) {
      const bool chasing = goes_for_ball(mate.action);
      const bool contends = mate.has_ball || chasing ||
                            (mate.behavior && wants_ball(*mate.behavior, mate.region, ball,
                                                         in.field, in.robot, chasing, params));
      if (!contends) continue;
      double key = -kInfinity;
      if (!mate.has_ball) {
        key = mate.heading ? time_to_reach(Pose{mate.position, *mate.heading}, ball, in.robot)
                           : (ball - mate.position).norm() / in.robot.max_speed;
        if (chasing) key -= params.chase_margin;
      }
      if (key < own_key || (key == own_key && mate.number < in.number)) return true;
    } else {
      const double distance = (ball - mate.position).norm();
      if (distance > contest_distance(in.robot, in.ball_spec, params)) continue;
      if (distance / in.robot.max_speed + params.chase_margin < own_key) return true;
    }
  }
  return false;
}

BehaviorDecision decide(const BehaviorInput& in, const BehaviorParams& params) {
  const Box region = region_box(in.region, in.field);
  if (!in.ball.known) return out_of_goal_area(seek(in, params, region), in);
  const bool chasing = goes_for_ball(in.previous_action);
  const bool in_region =
      region.contains(in.ball.position, chasing ? region_margin(in.robot, params) : 0.0);
  // A ball that only the goalkeeper can take (keepers_ball()) is left to it, when there is one.
  bool leave_to_keeper = false;
  if (in.behavior != ir::Behavior::KeepGoal && keepers_ball(in)) {
    for (const TeammateInfo& mate : in.teammates) {
      if (mate.reported && mate.behavior == ir::Behavior::KeepGoal) leave_to_keeper = true;
    }
  }
  if (controls_ball(in) && !leave_to_keeper) {
    BehaviorDecision out = with_ball(in, params);
    out.ball_in_region = in_region;
    return out;
  }
  const bool wanted = !leave_to_keeper && wants_ball(in.behavior, in.region, in.ball.position,
                                                     in.field, in.robot, chasing, params);
  // A robot that has the ball but not in front of it goes round to take it, whoever else wants it.
  if ((in.has_ball && !leave_to_keeper) || (wanted && !yields_to_teammate(in, params))) {
    BehaviorDecision out = chase(in);
    out.ball_in_region = in_region;
    return out_of_goal_area(out, in);
  }
  BehaviorDecision out = hold_or_move(in, params, position_for(in, params, region));
  out.ball_in_region = in_region;
  out.yielded = wanted;  // it wanted the ball, so it got here by yielding
  return out_of_goal_area(out, in);
}

}  // namespace huddle::sim::behavior
