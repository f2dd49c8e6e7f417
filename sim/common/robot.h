// The few plain types every simulator layer speaks of: which robot, where it stands, and what
// its motion layer is asked to do. One definition here, so that physics, the radio, the cameras
// and the agents hand each other the same types instead of copying fields between look-alikes.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <compare>
#include <numbers>
#include <optional>

namespace huddle::sim {

inline constexpr int kHome = 0;  // defends negative x (world coordinates)
inline constexpr int kAway = 1;  // defends positive x

struct RobotId {
  int team = kHome;  // kHome or kAway
  int number = 1;    // 1..team size, as the playbook's FIXED and self.number count
  friend auto operator<=>(const RobotId&, const RobotId&) = default;
};

struct Pose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  double heading = 0;                                  // rad, counter-clockwise from +x
};

// `angle` in [-pi, pi).
inline double wrap_angle(double angle) {
  const double two_pi = 2 * std::numbers::pi;
  const double shifted = angle + std::numbers::pi;
  // Most angles are already in range: there fmod is the identity, so skip the call (a few
  // percent of a match); the result is bit for bit the same.
  if (shifted >= 0 && shifted < two_pi) return shifted - std::numbers::pi;
  double wrapped = std::fmod(shifted, two_pi);
  if (wrapped < 0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

// The unit vector at `angle`.
inline Eigen::Vector2d direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

// What a robot's motion layer is asked to do. Commands persist until replaced, so an agent that
// decides at camera rate drives physics stepping at 100 Hz. Limits come from the robot's
// RobotSpec: speed and acceleration are clamped (the acceleration limit is the drive and the
// floor friction: a robot told to stop brakes at max_acceleration), turn rate too. Robots are
// holonomic: the velocity need not point along the heading (AIBOs walk sideways; middle-size
// bases of the time were often omnidirectional), which keeps this layer independent of gait.
struct MotionCommand {
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s, world frame, desired
  double turn_rate = 0;                                // rad/s, desired, used without `heading`
  std::optional<double> heading;                       // rad: turn towards it (at max turn rate)
  // A kick: armed until it fires or the command is replaced. It fires at the first step at which
  // the ball is within kick_reach of the robot's surface, inside kick_half_angle of its heading,
  // and `kick_direction` points away from the robot (it cannot kick the ball through itself), and
  // not within kick_recovery of the robot's last kick.
  bool kick = false;
  Eigen::Vector2d kick_direction = Eigen::Vector2d::UnitX();  // world frame, any length > 0
  double kick_speed = 0;  // m/s given to the ball, clamped to RobotSpec::kick_speed
  // Dribble: while the ball is within dribble_distance in front, it is held just in front of the
  // robot, and the robot is limited to dribble_speed; a robot not yet holding it takes hold only
  // of a ball coming at it no faster than trap_speed(). When several robots could kick or hold the
  // ball in one step, only the nearest does (exact ties alternate between steps); the others'
  // kicks stay armed.
  bool dribble = false;
  friend bool operator==(const MotionCommand&, const MotionCommand&) = default;
};

}  // namespace huddle::sim
