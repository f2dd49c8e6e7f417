#include "sim/world/ball_filter.h"

#include <Eigen/Core>
#include <algorithm>

namespace huddle::sim::world {

BallFilter::BallFilter(double process_noise, const Eigen::Vector2d& position,
                       double position_stddev, double velocity_stddev)
    : process_noise_(process_noise) {
  reset(position, position_stddev * position_stddev * Eigen::Matrix2d::Identity(), velocity_stddev);
}

void BallFilter::predict(double dt) {
  if (!(dt > 0)) return;
  // x' = F x and P' = F P Fᵀ + Q with F = [[I, dt I], [0, I]], written out: F adds dt times the
  // velocity rows to the position rows, Fᵀ the same for columns. The world model predicts at
  // every decision of every robot, and two 4 x 4 products cost several times this.
  state_.head<2>() += dt * state_.tail<2>();
  covariance_.topRows<2>() += dt * covariance_.bottomRows<2>();
  covariance_.leftCols<2>() += dt * covariance_.rightCols<2>();
  // Discrete white-noise-acceleration model, per axis [[dt³/3, dt²/2], [dt²/2, dt]] * q.
  const double q = process_noise_;
  for (int axis = 0; axis < 2; ++axis) {
    covariance_(axis, axis) += q * dt * dt * dt / 3;
    covariance_(axis, axis + 2) += q * dt * dt / 2;
    covariance_(axis + 2, axis) += q * dt * dt / 2;
    covariance_(axis + 2, axis + 2) += q * dt;
  }
}

namespace {

// The inverse of a symmetric positive definite 2 x 2 matrix in closed form: S = P + R with R a
// measurement covariance is never singular, and a general solver (LDLT) costs several times as
// much for the same four numbers.
Eigen::Matrix2d inverse_spd(const Eigen::Matrix2d& s) {
  const double a = s(0, 0);
  const double b = (s(0, 1) + s(1, 0)) / 2;
  const double d = s(1, 1);
  const double det = a * d - b * b;
  Eigen::Matrix2d inverse;
  inverse << d / det, -b / det, -b / det, a / det;
  return inverse;
}

}  // namespace

double BallFilter::distance_squared(const Eigen::Vector2d& z, const Eigen::Matrix2d& r) const {
  const Eigen::Vector2d innovation = z - position();
  const Eigen::Matrix2d s_inverse = inverse_spd(position_covariance() + r);
  return innovation.dot(s_inverse * innovation);
}

void BallFilter::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& r) {
  const Eigen::Matrix2d s_inverse = inverse_spd(position_covariance() + r);
  // K = P Hᵀ S⁻¹; with H picking the position, P Hᵀ is P's first two columns.
  const Eigen::Matrix<double, 4, 2> columns = covariance_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> gain = columns * s_inverse;
  state_ += gain * (z - position());
  // P' = (I - KH) P = P - K (P Hᵀ)ᵀ for the optimal gain: a 4 x 2 by 2 x 4 product where the
  // Joseph form takes three 4 x 4 ones (every robot updates at every sighting and every
  // teammate's report). Rounding cannot drive it indefinite here: every predict adds process
  // noise and every measurement brings its own R, so P stays far from singular; the average
  // with its transpose keeps it exactly symmetric.
  covariance_.noalias() -= gain * columns.transpose();
  // Evaluated first: written in place, the lower triangle would read the upper one's new values.
  covariance_ = ((covariance_ + covariance_.transpose()) / 2).eval();
}

void BallFilter::reset(const Eigen::Vector2d& z, const Eigen::Matrix2d& r, double velocity_stddev) {
  state_ << z, 0, 0;
  covariance_.setZero();
  covariance_.topLeftCorner<2, 2>() = r;
  covariance_.bottomRightCorner<2, 2>() =
      velocity_stddev * velocity_stddev * Eigen::Matrix2d::Identity();
}

void BallFilter::clamp(const Eigen::Vector2d& half_extent) {
  for (int axis = 0; axis < 2; ++axis) {
    const double limit = half_extent[axis];
    if (state_[axis] > limit) {
      state_[axis] = limit;
      state_[axis + 2] = std::min(state_[axis + 2], 0.0);
    } else if (state_[axis] < -limit) {
      state_[axis] = -limit;
      state_[axis + 2] = std::max(state_[axis + 2], 0.0);
    }
  }
}

}  // namespace huddle::sim::world
