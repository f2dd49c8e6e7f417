// The true state of the field at one instant, as the match runner copies it out of physics for
// the perception models. Plain data, no Box2D. Only sim/perception reads it: an agent's world
// model (sim/world) never includes this header, and a test checks that it does not.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/perception/pose.h"

namespace huddle::sim::perception {

using sim::RobotId;

struct TrueRobot {
  RobotId id;
  // False for a robot off the field (penalised, crashed): nobody sees it. It still perceives,
  // so that its agent keeps running.
  bool active = true;
  Pose pose;  // field coordinates (see pose.h)
};

struct TrueWorldView {
  double time = 0;  // s, match time
  // m, length along x (goal line to goal line) and width along y; known to every robot.
  Eigen::Vector2d field_size{6.0, 4.0};
  std::vector<TrueRobot> robots;
  Eigen::Vector2d ball_position = Eigen::Vector2d::Zero();  // m
  // m/s; the camera measures positions only, agents infer velocity from successive sightings.
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();
};

}  // namespace huddle::sim::perception
