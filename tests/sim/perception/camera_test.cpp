#include "sim/perception/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace huddle::sim::perception {
namespace {

// A camera that reports exactly what it sees, where it is.
CameraModel perfect_camera() {
  CameraModel model = legged_camera();
  model.range_noise = 0;
  model.bearing_noise = 0;
  model.miss_probability = 0;
  model.self_position_noise = 0;
  model.self_heading_noise = 0;
  return model;
}

TrueWorldView lone_robot(const Pose& pose) {
  TrueWorldView view;
  view.robots.push_back({{0, 1}, true, pose});
  return view;
}

bool inside_cone(const Pose& pose, const Eigen::Vector2d& target, const CameraModel& model) {
  const Eigen::Vector2d offset = target - pose.position;
  const double bearing = wrap_angle(std::atan2(offset.y(), offset.x()) - pose.heading);
  return offset.norm() <= model.range && std::abs(bearing) <= model.field_of_view / 2;
}

struct Spread {
  double mean = 0;
  double stddev = 0;
};

Spread spread(const std::vector<double>& values) {
  double sum = 0;
  double sum_sq = 0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  const double n = static_cast<double>(values.size());
  return {sum / n, std::sqrt(sum_sq / n - (sum / n) * (sum / n))};
}

TEST(CameraTest, ReportsTheBallExactlyWhenItIsInsideTheConeAndRange) {
  const CameraModel model = perfect_camera();
  const Pose pose{{-1.0, 0.5}, 0.4};
  TrueWorldView view = lone_robot(pose);
  Random placement = Random::stream(1, "test.placement");
  Random noise = Random::stream(1, "test.perception");
  int seen = 0;
  int unseen = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    view.ball_position = {placement.uniform(-3, 3), placement.uniform(-2, 2)};
    const Observation obs = observe(view, {0, 1}, model, noise);
    const bool expected = inside_cone(pose, view.ball_position, model);
    ASSERT_EQ(obs.ball.has_value(), expected) << view.ball_position.transpose();
    if (obs.ball) {
      EXPECT_NEAR((obs.ball->position - view.ball_position).norm(), 0, 1e-9);
      ++seen;
    } else {
      ++unseen;
    }
  }
  // Both sides of the cone's edge were exercised.
  EXPECT_GT(seen, 200);
  EXPECT_GT(unseen, 200);
}

TEST(CameraTest, NeverReportsARobotOutsideTheConeEvenWithNoise) {
  CameraModel model = legged_camera();
  model.miss_probability = 0;
  const Pose pose{{0.0, 0.0}, -2.5};
  TrueWorldView view = lone_robot(pose);
  // A grid of robots of both teams over the whole field.
  int expected = 0;
  for (int i = 0; i < 25; ++i) {
    for (int j = 0; j < 17; ++j) {
      const Eigen::Vector2d at(-3.0 + 0.25 * i + 0.01, -2.0 + 0.25 * j + 0.01);
      view.robots.push_back({{(i + j) % 2, 2}, true, {at, 0.0}});
      if (inside_cone(pose, at, model)) ++expected;
    }
  }
  ASSERT_GT(expected, 20);
  Random noise = Random::stream(2, "test.perception");
  for (int trial = 0; trial < 50; ++trial) {
    const Observation obs = observe(view, {0, 1}, model, noise);
    EXPECT_EQ(static_cast<int>(obs.robots.size()), expected);
    for (const auto& seen : obs.robots) {
      EXPECT_LE(seen.sighting.range, model.range * 1.5);  // noisy, but never from far away
    }
  }
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Spread sa = spread(a);
  const Spread sb = spread(b);
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - sa.mean) * (b[i] - sb.mean);
  return sum / static_cast<double>(a.size()) / (sa.stddev * sb.stddev);
}

TEST(CameraTest, RangeAndBearingNoiseHaveTheConfiguredSpread) {
  CameraModel model = perfect_camera();
  model.range_noise = 0.05;  // at 2 m: 0.1 m
  model.bearing_noise = 0.03;
  model.self_position_noise = 0.2;
  model.self_heading_noise = 0.07;
  const Pose pose{{0.5, -0.5}, 1.0};
  TrueWorldView view = lone_robot(pose);
  view.ball_position = pose.position + 2.0 * direction(pose.heading + 0.2);
  Random noise = Random::stream(3, "test.perception");
  std::vector<double> ranges, bearings, self_x, self_y, headings;
  for (int trial = 0; trial < 20000; ++trial) {
    const Observation obs = observe(view, {0, 1}, model, noise);
    ASSERT_TRUE(obs.ball);
    ranges.push_back(obs.ball->range);
    bearings.push_back(obs.ball->bearing);
    self_x.push_back(obs.self.position.x());
    self_y.push_back(obs.self.position.y());
    headings.push_back(obs.self.heading);
  }
  // 20000 samples: the stddev's own sampling error is about 0.5 %.
  EXPECT_NEAR(spread(ranges).mean, 2.0, 0.003);
  EXPECT_NEAR(spread(ranges).stddev, 0.1, 0.1 * 0.03);
  EXPECT_NEAR(spread(bearings).mean, 0.2, 0.001);
  EXPECT_NEAR(spread(bearings).stddev, 0.03, 0.03 * 0.03);
  EXPECT_NEAR(spread(self_x).mean, 0.5, 0.005);
  EXPECT_NEAR(spread(self_x).stddev, 0.2, 0.2 * 0.03);
  EXPECT_NEAR(spread(self_y).stddev, 0.2, 0.2 * 0.03);
  EXPECT_NEAR(spread(headings).mean, 1.0, 0.002);
  EXPECT_NEAR(spread(headings).stddev, 0.07, 0.07 * 0.03);
  // Range and bearing errors come from one draw, and so do x and y: they must still be
  // independent (a correlation's sampling error over 20000 is about 0.007).
  EXPECT_NEAR(correlation(ranges, bearings), 0.0, 0.03);
  EXPECT_NEAR(correlation(self_x, self_y), 0.0, 0.03);
  EXPECT_NEAR(correlation(self_x, headings), 0.0, 0.03);
}

TEST(CameraTest, ReportedCovarianceMatchesTheActualScatterOfSightings) {
  const CameraModel model = legged_camera();
  const Pose pose{{-2.0, 1.0}, -0.3};
  TrueWorldView view = lone_robot(pose);
  view.ball_position = pose.position + 3.0 * direction(pose.heading - 0.1);
  Random noise = Random::stream(4, "test.perception");
  std::vector<Eigen::Vector2d> errors;
  Eigen::Matrix2d reported = Eigen::Matrix2d::Zero();
  while (errors.size() < 20000) {
    const Observation obs = observe(view, {0, 1}, model, noise);
    if (!obs.ball) continue;
    errors.push_back(obs.ball->position - view.ball_position);
    reported += obs.ball->covariance;
  }
  const double n = static_cast<double>(errors.size());
  reported /= n;
  Eigen::Matrix2d actual = Eigen::Matrix2d::Zero();
  for (const auto& e : errors) actual += e * e.transpose() / n;
  // First-order model against the true scatter: within 10 % in every direction.
  for (const Eigen::Vector2d& u : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                   direction(pose.heading - 0.1), direction(pose.heading + 1.47)}) {
    const double want = u.dot(reported * u);
    EXPECT_NEAR(u.dot(actual * u), want, 0.1 * want) << u.transpose();
  }
}

TEST(CameraTest, SightingsMoveWithTheRobotsOwnLocalisationError) {
  CameraModel model = perfect_camera();
  model.self_position_noise = 0.3;
  const Pose pose{{0.0, 0.0}, 0.0};
  TrueWorldView view = lone_robot(pose);
  view.ball_position = {1.5, 0.2};
  Random noise = Random::stream(5, "test.perception");
  for (int trial = 0; trial < 200; ++trial) {
    const Observation obs = observe(view, {0, 1}, model, noise);
    ASSERT_TRUE(obs.ball);
    const Eigen::Vector2d self_error = obs.self.position - pose.position;
    const Eigen::Vector2d ball_error = obs.ball->position - view.ball_position;
    // The ball is where the robot believes it saw it: relative to its own estimate.
    EXPECT_NEAR((ball_error - self_error).norm(), 0, 1e-9);
  }
}

TEST(CameraTest, MissesVisibleObjectsAtTheConfiguredRate) {
  CameraModel model = perfect_camera();
  model.miss_probability = 0.25;
  TrueWorldView view = lone_robot({{0, 0}, 0});
  view.ball_position = {1.0, 0.0};
  Random noise = Random::stream(6, "test.perception");
  int seen = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    if (observe(view, {0, 1}, model, noise).ball) ++seen;
  }
  EXPECT_NEAR(seen / 10000.0, 0.75, 0.015);
}

TEST(CameraTest, SeesTeamsButNotNumbersNorItselfNorRobotsOffTheField) {
  CameraModel model = perfect_camera();
  TrueWorldView view = lone_robot({{0, 0}, 0});
  view.robots.push_back({{0, 3}, true, {{1.0, 0.1}, 0}});
  view.robots.push_back({{1, 2}, true, {{2.0, -0.2}, 0}});
  view.robots.push_back({{1, 4}, false, {{1.5, 0.0}, 0}});  // penalised, off the field
  Random noise = Random::stream(7, "test.perception");
  Observation obs = observe(view, {0, 1}, model, noise);
  ASSERT_EQ(obs.robots.size(), 2u);
  // Listed by bearing (right to left), not by id.
  EXPECT_EQ(obs.robots[0].team, 1);
  EXPECT_EQ(obs.robots[1].team, 0);
  EXPECT_EQ(obs.robots[0].number, 0);
  EXPECT_EQ(obs.robots[1].number, 0);

  model.identifies_numbers = true;
  obs = observe(view, {0, 1}, model, noise);
  EXPECT_EQ(obs.robots[0].number, 2);
  EXPECT_EQ(obs.robots[1].number, 3);
}

TEST(CameraTest, SameStreamGivesTheSameObservation) {
  TrueWorldView view = lone_robot({{0.2, 0.1}, 0.3});
  view.ball_position = {1.8, 0.9};
  view.robots.push_back({{1, 1}, true, {{1.2, 0.5}, 0}});
  Random a = Random::stream(8, "perception", 1);
  Random b = Random::stream(8, "perception", 1);
  Random c = Random::stream(8, "perception", 2);
  const CameraModel model = legged_camera();
  const Observation first = observe(view, {0, 1}, model, a);
  const Observation same = observe(view, {0, 1}, model, b);
  const Observation other = observe(view, {0, 1}, model, c);
  EXPECT_EQ(first.self.position, same.self.position);
  EXPECT_EQ(first.self.heading, same.self.heading);
  EXPECT_NE(first.self.position, other.self.position);
}

// The leagues' cameras as the papers describe them: the AIBO's narrow (< 60 degrees) lens at 30
// images a second; the middle-size league's wider one, seeing farther, at 25.
TEST(CameraTest, LeaguesCamerasAreThePapers) {
  const CameraModel legged = legged_camera();
  const CameraModel midsize = midsize_camera();
  EXPECT_LT(legged.field_of_view, 60.0 * std::numbers::pi / 180.0);
  EXPECT_GT(midsize.field_of_view, legged.field_of_view);
  EXPECT_GT(midsize.range, legged.range);
  EXPECT_EQ(legged.frame_rate, 30.0);
  EXPECT_EQ(midsize.frame_rate, 25.0);
}

TEST(CameraTest, RejectsAnUnknownRobotOrAnUnusableModel) {
  const TrueWorldView view = lone_robot({{0, 0}, 0});
  Random noise = Random::stream(9, "test.perception");
  EXPECT_THROW(observe(view, {1, 1}, legged_camera(), noise), std::invalid_argument);
  CameraModel broken = legged_camera();
  broken.miss_probability = 2;
  broken.range = -1;
  broken.frame_rate = 0;
  EXPECT_EQ(camera_model_problems(broken).size(), 3u);
  EXPECT_THROW(observe(view, {0, 1}, broken, noise), std::invalid_argument);
}

}  // namespace
}  // namespace huddle::sim::perception
