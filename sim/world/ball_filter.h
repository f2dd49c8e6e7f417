// A constant-velocity Kalman filter for the ball on the field plane: state (x, y, vx, vy),
// position measurements with their own covariance. The world model runs two of them (see
// world_model.h); this class knows nothing of where measurements come from.
#pragma once

#include <Eigen/Core>

namespace huddle::sim::world {

class BallFilter {
 public:
  // `process_noise`: m²/s³, spectral density of the white acceleration that the constant-
  // velocity model leaves unexplained (friction, bumps, kicks): over one second it adds about
  // `process_noise` (m/s)² to the velocity variance.
  BallFilter(double process_noise, const Eigen::Vector2d& position, double position_stddev,
             double velocity_stddev);

  // Advances the estimate by `dt` seconds (dt <= 0 does nothing).
  void predict(double dt);

  // Squared Mahalanobis distance of a position measurement `z` (covariance `r`) from the
  // prediction: about chi-squared with 2 degrees of freedom for a consistent measurement.
  double distance_squared(const Eigen::Vector2d& z, const Eigen::Matrix2d& r) const;

  // Fuses a position measurement `z` with covariance `r` (m²).
  void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& r);

  // Forgets the past: position `z` with covariance `r`, velocity zero with `velocity_stddev`.
  void reset(const Eigen::Vector2d& z, const Eigen::Matrix2d& r, double velocity_stddev);

  // Keeps the ball inside `half_extent` (m, from the centre along each axis), stopping the
  // velocity component that would carry it further: an unseen ball does not roll off forever.
  void clamp(const Eigen::Vector2d& half_extent);

  Eigen::Vector2d position() const { return state_.head<2>(); }
  Eigen::Vector2d velocity() const { return state_.tail<2>(); }
  Eigen::Matrix2d position_covariance() const { return covariance_.topLeftCorner<2, 2>(); }
  const Eigen::Vector4d& state() const { return state_; }
  const Eigen::Matrix4d& covariance() const { return covariance_; }

 private:
  double process_noise_;
  Eigen::Vector4d state_;
  Eigen::Matrix4d covariance_;
};

}  // namespace huddle::sim::world
