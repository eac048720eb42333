#include "engine/dem/motion/rigid_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine::dem {
namespace {

void Step(const RigidBodyInertia& in, const Eigen::Vector3d& f, const Eigen::Vector3d& t, double dt,
          RigidBodyState* s) {
  KickHalf(in, f, t, dt, s);
  Drift(dt, s);
  KickHalf(in, f, t, dt, s);
}

TEST(RigidBody, ConstantForceIsIntegratedExactly) {
  // Velocity Verlet is exact for constant acceleration: free fall.
  const RigidBodyInertia in{2e-4, {1e-9, 1e-9, 1e-9}};
  RigidBodyState s;
  s.velocity = {1.5, 0.0, 0.0};
  const Eigen::Vector3d g(0, 0, -9.81);
  const double dt = 1e-5;
  for (int k = 0; k < 10000; ++k) Step(in, in.mass * g, Eigen::Vector3d::Zero(), dt, &s);
  const double t = 1e4 * dt;
  EXPECT_NEAR(s.position.x(), 1.5 * t, 1e-12);
  EXPECT_NEAR(s.position.z(), -0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(s.velocity.z(), -9.81 * t, 1e-11);
}

TEST(RigidBody, TorqueFreeSymmetricTopPrecessesAtTheExactRate) {
  // I1 = I2 != I3: w3 is constant and (w1, w2) rotates at Omega = (I3 - I1)/I1 w3 in the
  // body frame. Second-order scheme: phase error O(dt^2), checked to 1e-6 rad after 1 s.
  const RigidBodyInertia in{1e-4, {2e-9, 2e-9, 3e-9}};
  RigidBodyState s;
  const double w3 = 40.0, a = 5.0;
  s.body_rate = {a, 0.0, w3};
  const double dt = 1e-5;
  const int steps = 100000;
  for (int k = 0; k < steps; ++k) Step(in, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), dt, &s);
  const double omega = (3e-9 - 2e-9) / 2e-9 * w3;
  const double t = steps * dt;
  EXPECT_NEAR(s.body_rate.z(), w3, 1e-9);
  const double phase = std::atan2(s.body_rate.y(), s.body_rate.x());
  const double expected = std::remainder(omega * t, 2 * std::numbers::pi);
  EXPECT_NEAR(std::remainder(phase - expected, 2 * std::numbers::pi), 0.0, 1e-6);
  EXPECT_NEAR(std::hypot(s.body_rate.x(), s.body_rate.y()), a, 1e-9);
}

TEST(RigidBody, FreeAsymmetricTopConservesEnergyAndAngularMomentum) {
  // Three distinct moments, spinning near the unstable middle axis: the hardest case.
  const RigidBodyInertia in{1e-4, {1e-9, 2e-9, 3.5e-9}};
  RigidBodyState s;
  s.body_rate = {0.5, 30.0, 1.0};
  const double e0 = KineticEnergy(in, s);
  const Eigen::Vector3d l0 = WorldAngularMomentum(in, s);
  for (int k = 0; k < 100000; ++k) Step(in, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-5, &s);
  EXPECT_NEAR(KineticEnergy(in, s) / e0, 1.0, 1e-6);
  EXPECT_LT((WorldAngularMomentum(in, s) - l0).norm() / l0.norm(), 1e-6);
  EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-14);
}

TEST(RigidBody, ConstantTorqueSpinsUpLinearly) {
  const RigidBodyInertia in{1e-4, {2e-9, 2e-9, 2e-9}};  // sphere-like: no gyroscopic term
  RigidBodyState s;
  const Eigen::Vector3d torque(0, 0, 4e-9);
  const double dt = 1e-5;
  for (int k = 0; k < 1000; ++k) Step(in, Eigen::Vector3d::Zero(), torque, dt, &s);
  EXPECT_NEAR(WorldAngularVelocity(s).z(), 2.0 * 1000 * dt, 1e-12);
  // Angle turned: w' t^2 / 2 = 2 * 0.01^2 / 2 = 1e-4 rad about z.
  const Eigen::AngleAxisd turned(s.orientation);
  EXPECT_NEAR(turned.angle(), 1e-4, 1e-12);
}

}  // namespace
}  // namespace sorter::engine::dem
