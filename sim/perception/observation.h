// What one robot perceives at one instant: its own localisation estimate and what its camera
// saw. Plain data holding nothing the robot could not know: no true pose, no robot ids (a camera
// sees a jersey colour, not a number), and each measurement's covariance as the robot's own
// sensor model gives it (a robot knows its calibration, not its actual error).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sim/perception/pose.h"

namespace huddle::sim::perception {

// One object seen by the camera. The camera measures range and bearing from the robot's true
// pose; the field position is that measurement placed on the robot's *estimated* pose, as a real
// robot must, so a localisation error shifts every sighting with it.
struct Sighting {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();    // m, field coordinates
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // m², of `position`
  double range = 0;                                      // m, measured
  double bearing = 0;  // rad, measured, relative to the robot's heading, counter-clockwise
};

struct RobotSighting {
  int team = 0;    // the jersey colour seen
  int number = 0;  // 0: not identified (the default: cameras see colours, not numbers)
  Sighting sighting;
};

struct Observation {
  double time = 0;  // s, match time of the snapshot
  int team = 0;     // the observing robot's own team and number: it knows who it is
  int number = 1;
  Eigen::Vector2d field_size{6.0, 4.0};  // m, from the rules
  Pose self;                             // self-localisation estimate, not the true pose
  double self_position_stddev = 0;       // m, per axis, as the localiser claims
  double self_heading_stddev = 0;        // rad
  std::optional<Sighting> ball;
  std::vector<RobotSighting> robots;  // teammates and opponents in view, in no useful order
};

}  // namespace huddle::sim::perception
