#include "sim/perception/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace huddle::sim::perception {

namespace {

// Where the camera puts an object at `target`, or nothing when it is outside the cone, beyond
// range, or missed. Range and bearing come from the true pose (that is the physics of the
// camera); the field position from the estimated pose (that is what the robot can compute).
// `facing` is the unit vector of the true heading and `cos_half_fov` the cosine of half the field
// of view, computed once per observation: most objects are outside the narrow cone, and a dot
// product rejects them before any trigonometry. The margin leaves the objects on the cone's edge
// to the exact bearing test, so rounding never decides differently from it.
std::optional<Sighting> sight(const Pose& truth, const Eigen::Vector2d& facing, double cos_half_fov,
                              const Observation& seer, const Eigen::Vector2d& target,
                              const CameraModel& model, Random& random) {
  const Eigen::Vector2d offset = target - truth.position;
  const double range = offset.norm();
  if (range > model.range) return std::nullopt;
  if (offset.dot(facing) < range * cos_half_fov - 1e-9 * (1 + range)) return std::nullopt;
  const double bearing = wrap_angle(std::atan2(offset.y(), offset.x()) - truth.heading);
  if (std::abs(bearing) > model.field_of_view / 2) return std::nullopt;
  if (random.chance(model.miss_probability)) return std::nullopt;

  const double range_stddev = model.range_noise * range;
  Sighting s;
  const Random::NormalPair noise = random.normal_pair();
  s.range = std::max(0.0, range + range_stddev * noise.first);
  s.bearing = wrap_angle(bearing + model.bearing_noise * noise.second);
  const double angle = seer.self.heading + s.bearing;
  const Eigen::Vector2d along = direction(angle);
  s.position = seer.self.position + s.range * along;
  // First-order covariance as the robot's own model gives it, from the *measured* range: the
  // localisation error shifts the point, range error acts along the line of sight, bearing and
  // heading errors across it.
  const double measured_range_stddev = model.range_noise * s.range;
  const double angle_variance = model.bearing_noise * model.bearing_noise +
                                seer.self_heading_stddev * seer.self_heading_stddev;
  // Written out (across is along turned a quarter): a I + b along alongᵀ + c across acrossᵀ.
  const double a = seer.self_position_stddev * seer.self_position_stddev;
  const double b = measured_range_stddev * measured_range_stddev;
  const double c = s.range * s.range * angle_variance;
  const double xx = along.x() * along.x();
  const double yy = along.y() * along.y();
  const double xy = along.x() * along.y();
  s.covariance << a + b * xx + c * yy, (b - c) * xy, (b - c) * xy, a + b * yy + c * xx;
  return s;
}

}  // namespace

CameraModel legged_camera() { return CameraModel{}; }

CameraModel midsize_camera() {
  CameraModel model;
  model.field_of_view = 1.57;
  model.range = 6.0;
  model.range_noise = 0.05;
  model.bearing_noise = 0.02;
  model.miss_probability = 0.05;
  model.self_position_noise = 0.08;
  model.self_heading_noise = 0.03;
  model.frame_rate = 25.0;
  return model;
}

namespace {

// Every check of a model, reporting each problem as its quantity and what is wrong with it
// (`what` empty: the problem is all in `wrong`). observe() runs it without building strings.
template <typename Report>
void check_model(const CameraModel& model, Report&& report) {
  auto non_negative = [&](double value, const char* what) {
    if (!(std::isfinite(value) && value >= 0)) report(what, " must be a finite number >= 0");
  };
  if (!(model.field_of_view > 0 && model.field_of_view <= 2 * std::numbers::pi)) {
    report("", "field of view must be in (0, 2 pi] rad");
  }
  non_negative(model.range, "range");
  non_negative(model.range_noise, "range noise");
  non_negative(model.bearing_noise, "bearing noise");
  non_negative(model.self_position_noise, "self position noise");
  non_negative(model.self_heading_noise, "self heading noise");
  if (!(model.miss_probability >= 0 && model.miss_probability <= 1)) {
    report("", "miss probability must be in [0, 1]");
  }
  if (!(std::isfinite(model.frame_rate) && model.frame_rate > 0)) {
    report("", "frame rate must be a finite number of images per second > 0");
  }
}

}  // namespace

std::vector<std::string> camera_model_problems(const CameraModel& model) {
  std::vector<std::string> problems;
  check_model(model, [&](const char* what, const char* wrong) {
    problems.push_back(std::string(what) + wrong);
  });
  return problems;
}

void observe(const TrueWorldView& view, RobotId self, const CameraModel& model, Random& random,
             Observation& out) {
  bool usable = true;
  check_model(model, [&](const char*, const char*) { usable = false; });
  if (!usable) {
    throw std::invalid_argument("invalid camera model: " + camera_model_problems(model).front());
  }
  const auto me = std::find_if(view.robots.begin(), view.robots.end(),
                               [&](const TrueRobot& robot) { return robot.id == self; });
  if (me == view.robots.end()) {
    throw std::invalid_argument("robot " + std::to_string(self.number) + " of team " +
                                std::to_string(self.team) + " is not in the view");
  }
  const Pose& truth = me->pose;

  out.time = view.time;
  out.team = self.team;
  out.number = self.number;
  out.field_size = view.field_size;
  const Random::NormalPair position_noise = random.normal_pair();
  out.self.position = {truth.position.x() + model.self_position_noise * position_noise.first,
                       truth.position.y() + model.self_position_noise * position_noise.second};
  out.self.heading = wrap_angle(random.normal(truth.heading, model.self_heading_noise));
  out.self_position_stddev = model.self_position_noise;
  out.self_heading_stddev = model.self_heading_noise;

  const Eigen::Vector2d facing = direction(truth.heading);
  const double cos_half_fov = std::cos(model.field_of_view / 2);
  out.ball = sight(truth, facing, cos_half_fov, out, view.ball_position, model, random);

  out.robots.clear();
  for (const TrueRobot& robot : view.robots) {
    if (robot.id == self || !robot.active) continue;
    if (auto s = sight(truth, facing, cos_half_fov, out, robot.pose.position, model, random)) {
      out.robots.push_back({robot.id.team, model.identifies_numbers ? robot.id.number : 0, *s});
    }
  }
  // Listed by what was measured, never in the view's order, which would betray identities.
  std::sort(out.robots.begin(), out.robots.end(),
            [](const RobotSighting& a, const RobotSighting& b) {
              return a.sighting.bearing < b.sighting.bearing;
            });
}

Observation observe(const TrueWorldView& view, RobotId self, const CameraModel& model,
                    Random& random) {
  Observation out;
  observe(view, self, model, random, out);
  return out;
}

}  // namespace huddle::sim::perception
