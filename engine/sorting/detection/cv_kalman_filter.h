// The Kalman filter of one track (PHYSICS.md §5 tracking): a constant-velocity model in the
// belt plane with state s = (x, y, v_x, v_y) and position measurements z = (x, y).
//
//   predict:  s <- F s,  P <- F P F^T + Q      F = [I  dt I; 0  I]
//   update:   S = H P H^T + R,  K = P H^T S^-1,  s <- s + K (z - H s)
//             P <- (I - K H) P (I - K H)^T + K R K^T      (Joseph form: stays symmetric
//                                                          and positive definite)
// Process noise is the continuous white-acceleration model: each axis is driven by an
// acceleration of spectral density q (m^2/s^3), which over dt gives per axis
//   Q_axis = q [dt^3/3  dt^2/2; dt^2/2  dt]
// so that the velocity diffuses by sqrt(q dt). The two axes may have their own q (along and
// across the belt: friction accelerates a particle along the belt, hardly across it).
// Measurement noise R = sigma^2 I.
#pragma once

#include <Eigen/Core>

#include "engine/core/state_stream.h"

namespace sorter::engine::sorting {

Eigen::Matrix4d CvTransition(double dt);
Eigen::Matrix4d CvProcessNoise(double dt, double q);
Eigen::Matrix4d CvProcessNoise(double dt, double q_x, double q_y);

class CvKalmanFilter {
 public:
  // Starts at a measured position with standard deviation position_sigma (m) and a velocity
  // guess with standard deviation velocity_sigma (m/s) in each component, uncorrelated.
  CvKalmanFilter(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity, double position_sigma,
                 double velocity_sigma);

  // REQUIRES: dt >= 0, q >= 0.
  void Predict(double dt, double q);
  // REQUIRES: dt >= 0, q_x >= 0, q_y >= 0: spectral densities along x and y.
  void Predict(double dt, double q_x, double q_y);
  // Covariance of the innovation z - H s for a measurement with noise sigma (m).
  Eigen::Matrix2d InnovationCovariance(double sigma) const;
  void Update(const Eigen::Vector2d& z, double sigma);

  const Eigen::Vector4d& mean() const { return mean_; }
  const Eigen::Matrix4d& covariance() const { return covariance_; }
  Eigen::Vector2d position() const { return mean_.head<2>(); }
  Eigen::Vector2d velocity() const { return mean_.tail<2>(); }

  // Checkpoints: the mean and covariance, bit for bit.
  void SaveState(StateWriter* out) const;
  bool LoadState(StateReader* in);

 private:
  Eigen::Vector4d mean_;
  Eigen::Matrix4d covariance_;
};

}  // namespace sorter::engine::sorting
