// One robot's camera and self-localisation: TrueWorldView in, Observation out.
//
// The camera sees the ball and robots inside a cone (field of view, range) around the robot's
// true heading. Each visible object is missed with a fixed probability; otherwise its range and
// bearing are measured with Gaussian noise (range noise proportional to range) and placed on
// the robot's own pose estimate. Occlusion is ignored: a robot behind another is still seen,
// and objects are points (a ball half inside the cone is either in or out by its centre). Both
// simplifications favour perception; the limited cone is what the papers' robots fight with.
#pragma once

#include <string>
#include <vector>

#include "sim/common/random.h"
#include "sim/perception/observation.h"
#include "sim/perception/true_world_view.h"

namespace huddle::sim::perception {

struct CameraModel {
  double field_of_view = 0.99;    // rad, full horizontal angle centred on the heading (AIBO: 57°)
  double range = 3.5;             // m, farthest object seen
  double range_noise = 0.08;      // stddev of the measured range per metre of range (m/m)
  double bearing_noise = 0.03;    // rad, stddev of the measured bearing
  double miss_probability = 0.1;  // 0..1, chance that a visible object goes unreported
  // Whether robots in view are reported with their numbers. Real robots see the colour of a
  // team, not a number: keep this false except to study perfect identification.
  bool identifies_numbers = false;
  // Self-localisation (on a real robot, the camera seeing landmarks), drawn afresh at each
  // observation around the true pose.
  double self_position_noise = 0.1;  // m, stddev per axis
  double self_heading_noise = 0.05;  // rad, stddev
  // Hz, images a second, > 0: a robot sees and decides once per image (sim/match/match.h). The
  // ERS-7's camera delivers 30.
  double frame_rate = 30.0;
};

// The four-legged league (McMillen–Veloso): a narrow (< 60°), short, noisy camera.
CameraModel legged_camera();
// The middle-size league (Spaan et al.): a wider, longer, steadier camera, at 25 images a second.
CameraModel midsize_camera();

// What is wrong with a model, one line per problem; empty when it is usable. observe() throws
// std::invalid_argument on a model with problems.
std::vector<std::string> camera_model_problems(const CameraModel& model);

// What robot `self` perceives of `view`. `random` is that robot's own perception stream
// (Random::stream(seed, "perception", robot index)), so robots never share noise. Throws
// std::invalid_argument when `self` is not in the view.
Observation observe(const TrueWorldView& view, RobotId self, const CameraModel& model,
                    Random& random);
// The same, into `out`, reusing its storage (no allocation once its vector has grown).
void observe(const TrueWorldView& view, RobotId self, const CameraModel& model, Random& random,
             Observation& out);

}  // namespace huddle::sim::perception
