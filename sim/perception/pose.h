// A robot's position and heading on the field, and the angle arithmetic every user of one needs.
#pragma once

#include "sim/common/robot.h"

namespace huddle::sim::perception {

// Field coordinates: metres, origin at the centre spot, x along the field (goal line to goal
// line), y across it; heading in radians from +x, counter-clockwise.
using sim::direction;
using sim::Pose;
using sim::wrap_angle;

}  // namespace huddle::sim::perception
