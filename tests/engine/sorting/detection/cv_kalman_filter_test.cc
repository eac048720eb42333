// The constant-velocity Kalman filter: process noise and one update against closed forms;
// on noise-free constant-velocity data the state converges to the exact velocity and the
// covariance shrinks to a steady state.
#include "engine/sorting/detection/cv_kalman_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

namespace sorter::engine::sorting {
namespace {

TEST(CvKalmanFilter, ProcessNoiseIsTheWhiteAccelerationModel) {
  const Eigen::Matrix4d q = CvProcessNoise(0.5, 2.0);
  // q dt^3/3, q dt^2/2, q dt with dt = 0.5, q = 2 (binary fractions: exact).
  EXPECT_EQ(q(0, 0), 1.0 / 12.0);
  EXPECT_EQ(q(1, 1), 1.0 / 12.0);
  EXPECT_EQ(q(0, 2), 0.25);
  EXPECT_EQ(q(2, 0), 0.25);
  EXPECT_EQ(q(1, 3), 0.25);
  EXPECT_EQ(q(2, 2), 1.0);
  EXPECT_EQ(q(3, 3), 1.0);
  EXPECT_EQ(q(0, 1), 0.0);
  EXPECT_EQ(q(0, 3), 0.0);
  EXPECT_EQ(q(2, 3), 0.0);
}

TEST(CvKalmanFilter, OneUpdateIsTheScalarKalmanGainPerAxis) {
  // Uncorrelated prior: each position moves by P / (P + R) of the innovation.
  CvKalmanFilter f(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), 2.0, 1.0);
  f.Update(Eigen::Vector2d(1.0, -2.0), 1.0);
  EXPECT_DOUBLE_EQ(f.position().x(), 0.8);   // 4 / (4 + 1)
  EXPECT_DOUBLE_EQ(f.position().y(), -1.6);
  EXPECT_DOUBLE_EQ(f.velocity().x(), 1.0);  // uncorrelated with position: unchanged
  EXPECT_DOUBLE_EQ(f.covariance()(0, 0), 0.8);  // 4 * 1 / (4 + 1)
  EXPECT_DOUBLE_EQ(f.covariance()(2, 2), 1.0);
}

TEST(CvKalmanFilter, ConvergesToTheExactVelocityOnNoiseFreeData) {
  const double dt = 0.005, q = 0.01, sigma = 1e-4;
  const Eigen::Vector2d p0(-0.10, 0.05), v(1.3, -0.04);
  CvKalmanFilter f(p0, Eigen::Vector2d::Zero(), sigma, 3.0);
  const double initial_velocity_variance = f.covariance()(2, 2);
  double previous_velocity_variance = initial_velocity_variance;
  for (int k = 1; k <= 200; ++k) {
    f.Predict(dt, q);
    f.Update(p0 + v * (k * dt), sigma);
    const double velocity_variance = f.covariance()(2, 2);
    // Started above its steady state, the Riccati recursion decreases monotonically.
    EXPECT_LE(velocity_variance, previous_velocity_variance * (1.0 + 1e-12)) << "frame " << k;
    previous_velocity_variance = velocity_variance;
  }
  // With q > 0 the error decays geometrically; what is left is rounding of positions
  // ~0.1 m divided by the 5 ms step (~1e-14 m/s).
  EXPECT_NEAR(f.velocity().x(), v.x(), 1e-9);
  EXPECT_NEAR(f.velocity().y(), v.y(), 1e-9);
  EXPECT_NEAR(f.position().x(), p0.x() + v.x() * 1.0, 1e-12);
  EXPECT_LT(previous_velocity_variance, 1e-4 * initial_velocity_variance);
  EXPECT_LT(f.covariance()(0, 0), sigma * sigma);  // better than one measurement
  // Joseph form: symmetric and positive definite.
  EXPECT_LT((f.covariance() - f.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-20);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(f.covariance()).eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace sorter::engine::sorting
