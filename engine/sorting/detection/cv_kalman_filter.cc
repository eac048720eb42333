#include "engine/sorting/detection/cv_kalman_filter.h"

#include <Eigen/LU>
#include <cassert>

namespace sorter::engine::sorting {

Eigen::Matrix4d CvTransition(double dt) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = dt;
  f(1, 3) = dt;
  return f;
}

Eigen::Matrix4d CvProcessNoise(double dt, double q) { return CvProcessNoise(dt, q, q); }

Eigen::Matrix4d CvProcessNoise(double dt, double q_x, double q_y) {
  const double dt2 = dt * dt;
  Eigen::Matrix4d noise = Eigen::Matrix4d::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    const double q = axis == 0 ? q_x : q_y;
    noise(axis, axis) = q * dt2 * dt / 3.0;
    noise(axis, axis + 2) = noise(axis + 2, axis) = q * dt2 / 2.0;
    noise(axis + 2, axis + 2) = q * dt;
  }
  return noise;
}

CvKalmanFilter::CvKalmanFilter(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                               double position_sigma, double velocity_sigma) {
  mean_ << position, velocity;
  const double pv = position_sigma * position_sigma;
  const double vv = velocity_sigma * velocity_sigma;
  covariance_ = Eigen::Vector4d(pv, pv, vv, vv).asDiagonal();
}

void CvKalmanFilter::Predict(double dt, double q) { Predict(dt, q, q); }

void CvKalmanFilter::Predict(double dt, double q_x, double q_y) {
  assert(dt >= 0.0 && q_x >= 0.0 && q_y >= 0.0);
  const Eigen::Matrix4d f = CvTransition(dt);
  mean_ = f * mean_;
  covariance_ = f * covariance_ * f.transpose() + CvProcessNoise(dt, q_x, q_y);
}

Eigen::Matrix2d CvKalmanFilter::InnovationCovariance(double sigma) const {
  return covariance_.topLeftCorner<2, 2>() + sigma * sigma * Eigen::Matrix2d::Identity();
}

void CvKalmanFilter::Update(const Eigen::Vector2d& z, double sigma) {
  // H = [I 0], so P H^T is P's left two columns and H P H^T its top-left block.
  const Eigen::Matrix<double, 4, 2> pht = covariance_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> gain = pht * InnovationCovariance(sigma).inverse();
  mean_ += gain * (z - mean_.head<2>());
  Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity();
  i_kh.leftCols<2>() -= gain;
  covariance_ = i_kh * covariance_ * i_kh.transpose() + sigma * sigma * gain * gain.transpose();
}

void CvKalmanFilter::SaveState(StateWriter* w) const {
  w->Dense(mean_);
  w->Dense(covariance_);
}

bool CvKalmanFilter::LoadState(StateReader* r) { return r->Dense(&mean_) && r->Dense(&covariance_); }

}  // namespace sorter::engine::sorting
