// The exact-relaxation drag step: the closed-form solution for a constant rate, no
// overshoot at any k dt, terminal settling of a light grain, and a particle catching up
// with a uniform air stream.
#include "engine/fluid/drag_relaxation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine::fluid {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

DragShape Sphere(double d, double density) { return {density * kPi / 6.0 * d * d * d, d, 1.0}; }
double Cross(double d) { return kPi / 4.0 * d * d; }

// Terminal fall speed of a sphere in still air, by bisection on drag = weight.
double TerminalSpeed(const DragShape& s, const AirProperties& air) {
  double lo = 0.0, hi = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const DragRate r = ComputeDragRate(s, Cross(s.d_eq), 1.0, Eigen::Vector3d(0.0, 0.0, mid), air);
    (r.k_per_s * mid > 9.81 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(RelaxVelocity, IsTheExactSolutionForAConstantRate) {
  // dv/dt = -k (v - u): v(t) = u + (v0 - u) exp(-k t). Steps compose exactly (up to
  // rounding, ~1e-13 after 1000 steps of values ~10 m/s).
  const Eigen::Vector3d v0(1.0, -2.0, 3.0), u(10.0, 0.0, -5.0);
  const double k = 37.0, dt = 1e-4;
  Eigen::Vector3d v = v0;
  for (int i = 0; i < 1000; ++i) v = RelaxVelocity(v, u, k, dt);
  const Eigen::Vector3d exact = u + (v0 - u) * std::exp(-k * 0.1);
  EXPECT_LT((v - exact).norm(), 1e-11);
  // One step of the whole interval gives the same.
  EXPECT_LT((RelaxVelocity(v0, u, k, 0.1) - exact).norm(), 1e-14);
  // k = 0: nothing changes.
  EXPECT_EQ(RelaxVelocity(v0, u, 0.0, dt), v0);
}

TEST(RelaxVelocity, NeverOvershootsTheAirVelocity) {
  // Explicit Euler would land at v + k dt (u - v), 1000 times past u; the exact step lands
  // on u (exp(-1000) underflows to 0) and never beyond it, at any k dt.
  const Eigen::Vector3d v(0.0, 2.0, -1.0), u(300.0, -1.0, 4.0);
  EXPECT_EQ(RelaxVelocity(v, u, 1e3, 1.0), u);
  for (double kdt : {1e-3, 0.5, 1.0, 2.0, 5.0, 30.0, 1e3}) {
    const Eigen::Vector3d next = RelaxVelocity(v, u, kdt / 1e-5, 1e-5);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE((next[c] - u[c]) * (v[c] - u[c]), 0.0) << "k dt = " << kdt << ", component " << c;
      EXPECT_LE(std::abs(next[c] - u[c]), std::abs(v[c] - u[c]));
    }
  }
  // The same through the drag step of a 5 um dust grain in a 300 m/s jet at a 0.1 ms step
  // (k dt ~ 3).
  const DragShape dust = Sphere(5e-6, 2500.0);
  const DragStepResult r = DragStep(dust, Cross(5e-6), 1.0, v, u, 1e-4, AirProperties{});
  EXPECT_GT(r.rate.k_per_s * 1e-4, 1.0);
  for (int c = 0; c < 3; ++c) EXPECT_GE((r.velocity[c] - u[c]) * (v[c] - u[c]), 0.0);
}

TEST(RelaxVelocity, LightGrainSettlesAtItsTerminalSpeed) {
  // A 0.1 mm grain of 2500 kg/m^3: v_t ~ 0.58 m/s, response time ~ 0.06 s. Relax, then add
  // g dt (splitting): the scheme settles at u + g dt/(1 - exp(-k dt)), k dt / 2 ~ 1e-4 above
  // v_t at dt = 1e-5 s; after 1 s (17 response times) the transient is gone. Hence 5e-4.
  const DragShape grain = Sphere(0.1e-3, 2500.0);
  const AirProperties air;
  const double vt = TerminalSpeed(grain, air), dt = 1e-5;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < 100000; ++i) {
    v = DragStep(grain, Cross(grain.d_eq), 1.0, v, Eigen::Vector3d::Zero(), dt, air).velocity + kGravity * dt;
  }
  EXPECT_NEAR(-v.z() / vt, 1.0, 5e-4);
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
}

TEST(RelaxVelocityWithAcceleration, TerminalSpeedIsExactAtAnyStep) {
  // With gravity inside the exact solution the fixed point is u + g/k(v): the terminal
  // speed itself, at k dt = 0.2 as at k dt = 3, to the bisection's precision.
  const DragShape grain = Sphere(0.1e-3, 2500.0);
  const AirProperties air;
  const double vt = TerminalSpeed(grain, air);
  for (double dt : {0.01, 0.2}) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int i = 0; i < 300; ++i) {  // the iteration contracts by <= 0.8 per step
      const DragRate r = ComputeDragRate(grain, Cross(grain.d_eq), 1.0, -v, air);
      v = RelaxVelocityWithAcceleration(v, Eigen::Vector3d::Zero(), r.k_per_s, kGravity, dt);
    }
    EXPECT_NEAR(-v.z() / vt, 1.0, 1e-9) << "dt = " << dt;
  }
  // k = 0 is free fall.
  EXPECT_EQ(RelaxVelocityWithAcceleration(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, kGravity, 0.5),
            0.5 * kGravity);
}

TEST(DragStep, ParticleCatchesUpWithAUniformStream) {
  // A light 0.5 mm particle (100 kg/m^3) at rest in 20 m/s air: its lag falls
  // monotonically, first as 1/t (Newton regime), then exponentially (Stokes, k ~ 13/s);
  // after 1.5 s it is below 0.01 um/s (about 2e-9 m/s expected).
  const DragShape p = Sphere(0.5e-3, 100.0);
  const AirProperties air;
  const Eigen::Vector3d u(20.0, 0.0, 0.0);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double lag = u.norm();
  for (int i = 0; i < 150000; ++i) {
    v = DragStep(p, Cross(p.d_eq), 1.0, v, u, 1e-5, air).velocity;
    const double next = (u - v).norm();
    ASSERT_LE(next, lag) << "step " << i;
    ASSERT_LE(v.x(), u.x());
    lag = next;
  }
  EXPECT_LT(lag, 1e-8);
}

TEST(DragStep, ForceIsTheMeanOverTheStep) {
  // F = m (v_new - v)/dt = m (u - v)(1 - exp(-k dt))/dt, which is the instantaneous
  // m k (u - v) to within k dt / 2 for small k dt.
  const DragShape p = Sphere(4e-3, 2541.0);
  const AirProperties air;
  const Eigen::Vector3d v(1.5, 0.0, -0.5), u(60.0, 0.0, 35.0);
  const double dt = 1e-5;
  const DragStepResult r = DragStep(p, Cross(p.d_eq), 1.0, v, u, dt, air);
  const double k = r.rate.k_per_s;
  const Eigen::Vector3d mean = p.mass * (u - v) * (-std::expm1(-k * dt)) / dt;
  EXPECT_LT((r.force - mean).norm() / mean.norm(), 1e-9);
  const Eigen::Vector3d instantaneous = p.mass * k * (u - v);
  EXPECT_NEAR((r.force - instantaneous).norm() / instantaneous.norm(), 0.5 * k * dt, 0.1 * k * dt);
}

}  // namespace
}  // namespace sorter::engine::fluid
