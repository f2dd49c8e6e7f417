// A robot's position and heading on the field, and the angle arithmetic every user of one needs.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace huddle::sim::perception {

// Field coordinates: metres, origin at the centre spot, x along the field (goal line to goal
// line), y across it; heading in radians from +x, counter-clockwise.
struct Pose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  double heading = 0;                                  // rad, in [-pi, pi)
};

// The same angle in [-pi, pi).
inline double wrap_angle(double angle) {
  const double two_pi = 2 * std::numbers::pi;
  double wrapped = std::fmod(angle + std::numbers::pi, two_pi);
  if (wrapped < 0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

// Unit vector along `angle`.
inline Eigen::Vector2d direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

}  // namespace huddle::sim::perception
