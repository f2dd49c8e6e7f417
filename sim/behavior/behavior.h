// The region-based behaviours (McMillen & Veloso §3.3) that carry out every ir::Behavior: one
// pure function from what one robot believes to one motion command and the type of action it
// chose (Spaan et al.'s Tables 5 and 6: Turn, Move, Dribble, Shoot, Seek, Chase).
//
// A robot chases the ball when the ball is in its role's region and otherwise takes a good
// position inside the region, given by a role-dependent objective (see decide()). Regions
// overlap, so several robots may want the ball at once; they keep out of each other's way
// without negotiating (see yields_to_teammate()).
//
// Belief only: every input is what the robot itself estimated or was told, in its team frame
// (metres, origin at the centre spot, our goal at negative x, headings counter-clockwise from
// +x), and the rules' plain figures (sim/physics/profile.h: the field, the ball, the robot).
// Nothing here knows the physics world, the referee, the network or another robot's memory, and
// a test checks the includes of this folder.
//
// Deterministic and allocation-free: the same input gives the same decision bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "ir/ir.h"
#include "sim/perception/pose.h"
#include "sim/physics/profile.h"

namespace huddle::sim::behavior {

// What a robot is doing this tick, as Spaan et al. classify actions (their Tables 5 and 6), plus
// Stand for a robot that is not playing (the game is stopped, or it holds no role).
enum class ActionType : std::uint8_t {
  Turn,     // turning on the spot, at its position (facing the ball)
  Move,     // going to or holding its position in the region
  Dribble,  // with the ball, dribbling it towards their goal
  Shoot,    // with the ball, kicking at their goal
  Seek,     // the ball is lost: turning to look for it, then going where it was last believed
  Chase,    // going for the ball to gain control of it
  Stand,    // not acting: the game is stopped or the robot holds no role
};
inline constexpr int kActionTypes = 7;

// The actions that go for the ball: a teammate that reported one of them is after it.
constexpr bool goes_for_ball(ActionType action) {
  return action == ActionType::Chase || action == ActionType::Dribble ||
         action == ActionType::Shoot;
}

// What the robot's motion layer is asked to do (sim/common/robot.h, the type physics takes).
// Frames: decide() gives it in the team frame; the agent turns it into field coordinates.
using sim::MotionCommand;

// An axis-aligned rectangle of the field, metres, team frame.
struct Box {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  bool contains(const Eigen::Vector2d& p, double margin = 0) const {
    return p.x() >= min.x() - margin && p.x() <= max.x() + margin && p.y() >= min.y() - margin &&
           p.y() <= max.y() + margin;
  }
  Eigen::Vector2d clamp(const Eigen::Vector2d& p) const { return p.cwiseMax(min).cwiseMin(max); }
};

// A role's field-relative region (x and y from -1 to 1, ir.h) scaled to the field: x from
// -length/2 (our goal line) to +length/2, y from -width/2 to +width/2.
Box region_box(const ir::Region& region, const physics::FieldSpec& field);

// Tunables, with the reason for each default. Times in s. Every distance is derived from the
// profile (the robot's and the ball's size, the kick and the ball's rolling; the functions below
// the struct), so one set of defaults serves the legged and the middle-size field alike; the
// positioning offsets (support_*, attack_ahead) scale with the field's length.
struct BehaviorParams {
  // s added to a challenger's time to the ball before it displaces a robot already chasing: the
  // hysteresis that keeps two robots with nearly equal times from swapping the ball every tick
  // (a legged robot covers 0.17 m in 0.5 s).
  double chase_margin = 0.5;
  // Robot radii a ball may stray outside the region before a chasing robot gives it up, so that
  // a ball on the region's edge does not flip the robot between chasing and positioning (legged
  // 0.15 m, midsize 0.25 m: about the scatter of a ball seen from across the field on both).
  double region_hysteresis = 1.0;
  // Robot diameters beyond touching the ball within which a teammate seen (not heard) is taken
  // to be going for it: one step from the ball (legged 0.49 m, midsize 0.86 m).
  double contest_radius = 1.0;
  // Robot diameters from the ball that a robot that backs off, or positions itself, keeps: out
  // of the chaser's way, room for it to turn with the ball (legged 0.6 m, midsize 1.0 m).
  double clearance = 2.0;
  // A robot with the ball shoots from within the distance a kick rolls before it has lost this
  // fraction of its speed: the ball still arrives with pace (legged: 2.38 m, midsize 9.5 m; the
  // ball's rolling friction and drag, profile.h). Never from farther than the field is long.
  double shot_pace_lost = 0.5;
  // Fraction of the goal mouth (less a ball radius at each post) the heading's line must cross
  // the goal line within to shoot; it must also pass a seen goalkeeper by a robot's radius. A
  // ratio of the mouth, so the same on every field.
  double shoot_aim = 0.8;
  // s ahead that roam predicts the ball, and support/advance place themselves by.
  double roam_horizon = 1.0;
  // m, a position is reached within this; closer, the robot holds still and only turns.
  double arrive_tolerance = 0.05;
  // rad: facing the ball within this, a robot at its position is holding, not turning.
  double face_tolerance = 0.15;
  // How far along the line from our goal to the ball a defender stands (0: at the goal).
  double defend_fraction = 0.4;
  // m behind and beside the ball where support waits.
  double support_behind = 0.8;
  double support_beside = 0.6;
  // m ahead of the ball where attack and advance wait.
  double attack_ahead = 1.0;
  // Robot radii beyond touching the ball within which an opponent in front of a robot with the
  // ball contests it: the two are in a duel, and dribbling on only pushes the ball into the
  // opponent (legged 0.34 m, midsize 0.61 m centre to ball).
  double duel_reach = 1.0;
};

// The figures of BehaviorParams in metres for a robot of `robot`'s size and the profile's ball.
// m the ball may stray outside a chasing robot's region (region_hysteresis).
double region_margin(const physics::RobotSpec& robot, const BehaviorParams& params);
// m, robot centre to ball: a seen teammate this close contends for it (contest_radius).
double contest_distance(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                        const BehaviorParams& params);
// m, robot centre to ball, that a positioning robot keeps (clearance).
double clearance_distance(const physics::RobotSpec& robot, const BehaviorParams& params);
// m from the centre of their goal within which a robot with the ball shoots (shot_pace_lost):
// how far a kick at robot.kick_speed rolls, under the ball's constant rolling deceleration and
// its linear damping, before its speed is down by that fraction; at most `field_length`.
double shoot_range(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                   double field_length, const BehaviorParams& params);
// m, ball centre to an opponent's centre, within which an opponent contests the ball (duel_reach).
double duel_distance(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                     const BehaviorParams& params);
// m/s: the kick, at most robot.kick_speed, after which the ball rolls `distance` m and stops.
double kick_speed_for_roll(const physics::RobotSpec& robot, const physics::BallSpec& ball,
                           double distance);

// A teammate as this robot knows it: from its last report (heard within the communication
// timeout), or from a camera sighting of a robot in our colour that matches no report.
struct TeammateInfo {
  int number = 0;                                      // 1..team size; 0: seen, not identified
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, team frame
  std::optional<double> heading;                       // rad: reported; a sighting has none
  bool reported = false;                               // heard from; otherwise only seen
  bool has_ball = false;                               // it reported that it controls the ball
  ActionType action = ActionType::Stand;               // its last reported action (Stand: unknown)
  // Its role's behaviour and region when it reported a role of our playbook.
  std::optional<ir::Behavior> behavior;
  ir::Region region;
};

struct BallInfo {
  bool known = false;  // believed within the world model's ball_lost_after
  // m, team frame. When the ball is not known: where it was last believed to be, if ever.
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
  bool ever_known = false;  // the robot has believed in a ball position at some time
  double lost_for = 0;      // s since the ball stopped being known (0 while known)
};

struct BehaviorInput {
  int number = 1;  // this robot's number (the tie-break of yields_to_teammate)
  ir::Behavior behavior = ir::Behavior::Roam;
  ir::Region region;  // field-relative (ir.h)
  // The field and the ball as the rules give them (profile.h: plain data, no simulation).
  physics::FieldSpec field;
  physics::BallSpec ball_spec;  // its radius; what the robot believes of the ball is `ball`
  physics::RobotSpec robot;     // this robot's limits
  perception::Pose self;        // own pose estimate, team frame
  bool has_ball = false;        // the ball is within control distance of this robot
  BallInfo ball;
  std::span<const TeammateInfo> teammates;
  std::span<const Eigen::Vector2d> opponents;      // seen opponents, m, team frame
  ActionType previous_action = ActionType::Stand;  // this robot's action at its last tick
};

struct BehaviorDecision {
  MotionCommand command;  // team frame, within the robot's limits
  ActionType action = ActionType::Stand;
  bool ball_in_region = false;  // with the region's hysteresis for a robot already chasing
  bool yielded = false;         // it wanted the ball but backed off for a teammate
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // m, team frame: where it is heading
};

// Whether a robot with `behavior` in `region` goes for a ball at `ball` (m, team frame):
// the ball is in the region (widened by region_margin() for a robot of `robot`'s size when
// `chasing`), and for guard in the half of the region nearer our goal; advance and keep_goal's
// positioning never chase, except that keep_goal clears a ball in its region. Everyone a robot
// knows runs this same rule (teammates at this robot's size: a profile's robots are alike).
bool wants_ball(ir::Behavior behavior, const ir::Region& region, const Eigen::Vector2d& ball,
                const physics::FieldSpec& field, const physics::RobotSpec& robot, bool chasing,
                const BehaviorParams& params);

// The non-interference rule (McMillen & Veloso §3.3: robots in overlapping regions keep out of
// each other's way "using local information", without negotiating). A teammate contends for the
// ball when it has it, reported Chase, Dribble or Shoot, or reported a role that wants_ball()
// says goes for this ball; an unidentified teammate seen within contest_distance() of the ball
// contends too. Each robot's key is its time_to_reach() the ball (a seen robot's heading is
// unknown: distance over speed), minus chase_margin for a robot already chasing (its last action
// for itself, its reported action for a teammate), and minus infinity for one that has the
// ball. This robot yields when a reported contender has a smaller (key, number) — a strict total
// order, so among robots with the same view exactly one keeps chasing — or a seen one has a key
// smaller by chase_margin (without a number there is no tie-break, so a near tie goes to both).
// A goalkeeper never yields a ball in our goal area, or one at its edge that a field player
// could get behind only from inside the area: field players leave that ball to it (decide()).
bool yields_to_teammate(const BehaviorInput& input, const BehaviorParams& params);

// The behaviour for this tick. Outline (details in behavior.cpp):
//  - ball unknown: Seek (turn on the spot for a full turn, then go to where the ball was last
//    believed, turning as it goes); keep_goal and guard seek from their home position.
//  - a field player with a goalkeeper among its teammates leaves it a ball in our goal area or
//    at its edge, where the point it would line up at behind the ball is inside the area: it
//    neither takes nor chases it, even one it has.
//  - with the ball (has it and it is in front): dribble towards the centre of their goal at
//    dribble speed, round an opponent in the way; within shoot_range(), turn towards an open
//    line (a point within shoot_aim of the mouth whose line passes every seen opponent by a
//    robot's radius and the ball's), or without one towards the side of the mouth away from
//    their goalkeeper, and Shoot once the heading's line crosses the goal line within shoot_aim
//    of the mouth and clear of every opponent. keep_goal clears the ball up the field instead,
//    and so do defend, support and roam in our half with an opponent at the ball, when they face
//    up the field with the way ahead clear. In a duel (an opponent in front within
//    duel_distance() of the ball) a field player kicks the ball past it, as far off its heading
//    as a kick still fires (90 degrees less the kick's half angle): a shot along an open line
//    when in range, else a pass to the most advanced teammate with an open line, else a poke
//    into open space, too fast for the opponent to trap, that does not go back towards our
//    goal; with none of them open it dribbles on.
//  - ball wanted (wants_ball) and not yielding: Chase, approaching from behind the ball so that
//    the robot ends up facing their goal (from beyond the field's lines if need be: a ball by a
//    line is taken from between it and the wall).
//  - otherwise a position in the region, never closer than clearance_distance() to the ball,
//    facing it:
//      keep_goal  half a goal mouth out from our goal on the line to the ball (within the
//                 mouth's width); where a shot's path crosses its line when a ball rolls at the
//                 goal
//      defend     on the line from our goal to the ball, defend_fraction of the way out
//      guard      just outside our goal area, between the ball and the goal
//      support    support_behind behind the ball and support_beside to the side of the centre
//      roam       where the ball will be in roam_horizon, pulled a third towards the region's
//                 centre
//      attack     attack_ahead ahead of the ball, halfway from its y to the centre line
//      intercept  and dribble: the point of the region nearest the ball
//      advance    attack_ahead ahead of the ball, on the other side of the field from it
//    Every field player's position is kept out of our goal area (the illegal-defender rule).
// Action: Move while more than arrive_tolerance from the position, Turn when there but not facing
// the ball within face_tolerance, Move (holding) otherwise.
BehaviorDecision decide(const BehaviorInput& input, const BehaviorParams& params = {});

}  // namespace huddle::sim::behavior
