// League profiles: the field, the ball and the robots, as plain data (the robots' cameras are
// perception's: sim/perception/camera.h, legged_camera() and midsize_camera()). Every field
// comment gives the unit; the default member values are the `legged` profile's figures (the
// four-legged league of McMillen and Veloso), so `Profile{}` is a usable world, like Box2D's
// b2DefaultWorldDef(). Each figure's reason is given where it is set (here for `legged`, in
// profile.cpp for `midsize`).
//
// Coordinates throughout the simulator: metres, origin at the centre spot, x along the field
// (goal line to goal line), y across it, headings in radians counter-clockwise from +x.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace huddle::sim::physics {

struct FieldSpec {
  // m, goal line to goal line. McMillen–Veloso: "a field of 6m x 4m".
  double length = 6.0;
  // m, touchline to touchline.
  double width = 4.0;
  // m, the goal mouth between the inner faces of the posts: the four-legged rules' 800 mm goal.
  double goal_width = 0.8;
  // m, goal line to the back of the goal: deep enough to hold the ball wholly over the line (three
  // ball diameters), and short of the outer wall so the net, not the wall, stops a shot.
  double goal_depth = 0.25;
  // m, radius of each goal post (the posts stand on the goal line, just outside the mouth).
  double post_radius = 0.025;
  // m, from each line to the outer wall. The ball must be able to cross a line completely (more
  // than its diameter) so the referee sees it out, and a robot must fit behind a goal line. Must
  // be more than goal_depth: the goals sit inside the walls.
  double margin = 0.3;
  // m, depth of each goal area from the goal line into the field: the four-legged "crease" of
  // 650 mm x 1300 mm, where only the goalkeeper may stand (the illegal-defender rule).
  double goal_area_depth = 0.65;
  // m, width of each goal area across the field.
  double goal_area_width = 1.3;
  // m, radius of the centre circle: the four-legged rules' 360 mm circle.
  double centre_circle_radius = 0.18;
  // m, ball centre to robot centre: how close the restricted robots may come to a ball being put
  // back in play (kickoff, throw-in, dropped ball). The centre circle plus an AIBO's half length
  // (0.15 m) and a ball's width: the opponents cannot touch the ball before the kicker does.
  double keep_away_radius = 0.4;
  // m, how far inside the line an out-of-play ball is put back (throw-in and corner spots): two
  // ball diameters, so the ball does not roll straight out again.
  double restart_inset = 0.2;
};

struct BallSpec {
  // m. The four-legged league's orange ball is about 8.5 cm across.
  double radius = 0.0425;
  // kg. A hollow plastic ball of that size weighs a few tens of grams.
  double mass = 0.055;
  // m/s^2, the constant deceleration of rolling friction on carpet. With the damping below, a
  // 2.5 m/s kick rolls 3.4 m in 3 s (measured): an AIBO's strong kick crosses more than half the
  // field, as on real carpet.
  double rolling_deceleration = 0.6;
  // 1/s, Box2D linear damping on top (air and carpet drag growing with speed).
  double linear_damping = 0.2;
  // 0..1, bounce off walls, posts and robots.
  double restitution = 0.6;
};

struct RobotSpec {
  // m, the robot as a circle. An AIBO ERS-7 is about 0.3 m long with its head: radius 0.15 m.
  double radius = 0.15;
  // kg. ERS-7: 1.6 kg.
  double mass = 1.6;
  // m/s. AIBO walks of the CMPack era reached about 0.3–0.4 m/s forwards ("slow robots").
  double max_speed = 0.35;
  // m/s^2. A walk changes speed within a couple of steps: full speed in about 0.35 s.
  double max_acceleration = 1.0;
  // rad/s. AIBOs turned on the spot at roughly 100–120 degrees per second.
  double max_turn_rate = 2.0;
  // m/s, ball speed of the strongest kick (head or chest kick).
  double kick_speed = 2.5;
  // m, gap between robot and ball surfaces within which a kick or dribble reaches the ball.
  double kick_reach = 0.05;
  // s after a kick before the robot can kick again: a kick is a motion (an AIBO's head or chest
  // kick takes about half a second; a solenoid recharges).
  double kick_recovery = 0.5;
  // rad, half-angle of the cone in front of the robot (about its heading) where the ball must be
  // to be kicked or dribbled. 0.6 rad (about 35 degrees): the ball between the front legs.
  double kick_half_angle = 0.6;
  // m, gap between robot and ball surfaces within which dribbling keeps control of the ball.
  double dribble_distance = 0.05;
  // m/s, the robot's top speed while it dribbles the ball (an AIBO walks slowly with the ball
  // under its chin).
  double dribble_speed = 0.2;
  // m/s, the fastest a ball may come at the robot (relative to it) for the dribbler to take hold
  // of it: a quarter of the kick; a ball kicked past at more bounces off or rolls by.
  double trap_speed() const { return kick_speed / 4; }
};

struct Profile {
  std::string name = "legged";
  FieldSpec field;
  BallSpec ball;
  // Every field player; and the goalkeeper too unless `fixed_goalkeeper`.
  RobotSpec robot;
  // The robot numbered `goalkeeper_number` when `fixed_goalkeeper` (middle-size: a goalkeeper
  // with its own hardware). In the four-legged league all four AIBOs are identical and the
  // goalkeeper is a role, so this equals `robot`.
  RobotSpec goalkeeper;
  bool fixed_goalkeeper = false;
  int goalkeeper_number = 1;
  // Robots per team: "two teams of four Sony AIBO robots".
  int team_size = 4;
  // s of play per half: "two game halves of ten minutes each".
  double half_seconds = 600.0;
  // s, the fixed physics step: 100 Hz resolves a 5 m/s ball to 5 cm a step, about one ball
  // radius, and a 20-minute match stays near a second of physics.
  double step_seconds = 0.01;
  // Box2D solver iterations per step (its recommended 8 and 3).
  int velocity_iterations = 8;
  int position_iterations = 3;
};

// The four-legged league (McMillen–Veloso): the figures above.
Profile legged_profile();
// The middle-size league (Spaan–Vlassis–Groen): larger field, fast robots and a goalkeeper robot
// with its own hardware (their wide camera is perception's midsize_camera()). Figures and reasons
// in profile.cpp.
Profile midsize_profile();

// The built-in profile of that name, or nullptr. The pointer stays valid for the program's life.
const Profile* find_profile(std::string_view name);
// Names of the built-in profiles, in a stable order ("legged", "midsize").
std::span<const std::string_view> profile_names();

// The hardware of robot `number` (1..team_size): the goalkeeper's when it is the fixed
// goalkeeper, the field players' otherwise.
const RobotSpec& robot_spec(const Profile& profile, int number);

}  // namespace huddle::sim::physics
