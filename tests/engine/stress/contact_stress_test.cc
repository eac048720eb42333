// Stress cases of the contact model (issue 5): a very stiff contact (refused at too large a
// step with the safe step named, stable at the safe step), restitution near 0 and near 1,
// rolling friction at omega -> 0, a sphere exactly on a neighbour-cell boundary and one
// exactly on a plate's edge. Each asserts stability (finite state, nothing through a wall,
// no energy gain) and the analytic outcome with a stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "tests/engine/stress/stress_world.h"

namespace sorter::engine::dem::stress {
namespace {

// A sphere at speed v toward the floor without gravity, from a gap of `gap`: returns the
// rebound speed over v, once the contact has ended. Checks that it never sinks through the
// floor (centre below r / 2) and never gains energy.
double ReboundRatio(double e, double contact_time, double dt, double v, double gap) {
  DemModelConfig c = SphereConfig(e, 0.0, 0.0, dt);
  c.contact_time = contact_time;
  c.gravity.setZero();
  c.walls.plates = {HorizontalFloor(0.1)};
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  EXPECT_TRUE(AddSphere(&world, {0, 0, kRadius + gap}, {0, 0, -v}).ok());
  const double ke0 = world.KineticEnergy();
  StabilityLog log;
  auto above = [](const Eigen::Vector3d& x) { return x.z() > 0.5 * kRadius; };
  const long long budget = static_cast<long long>(4.0 * (gap / v + contact_time) / dt) + 100;
  bool touched = false;
  while (log.steps < budget && !(touched && world.contact_count() == 0)) {
    if (!StepChecked(&world, 1, &log, above)) return NAN;
    touched |= world.contact_count() > 0;
  }
  EXPECT_TRUE(touched) << "the contact was never found";
  EXPECT_LE(world.KineticEnergy(), ke0 * (1.0 + 1e-12)) << "a contact gained energy";
  EXPECT_LE(log.max_speed, v * (1.0 + 1e-12));
  return world.state().velocity[0].z() / v;
}

TEST(StressContact, VeryStiffContactIsRefusedAtTooLargeAStepNamingTheSafeStep) {
  DemModelConfig c = SphereConfig(0.5, 0.5, 0.0, 1e-7);
  c.contact_time = 1e-6;  // t_c / dt = 10 < 20
  DemModel model;
  const EngineError e = DemModel::Build(c, &model);
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("use a time step of at most 5e-08 s"), std::string::npos) << e.message;
}

TEST(StressContact, VeryStiffContactIsStableAtTheSafeStep) {
  // t_c = 1e-6 s at the named safe step 5e-8 s: 20 steps per contact, the engine's floor.
  // At so few steps the measured COR depends on where in a step the contact begins
  // (PHYSICS.md §3); the resolved value (2000 steps) is the requested e to 0.5 %. Tolerance
  // 5 %: the onset error at 20 steps is bounded by ~ pi / 20 of the impulse's first step.
  const double safe = ReboundRatio(0.5, 1e-6, 5e-8, 0.5, 1e-6);
  const double resolved = ReboundRatio(0.5, 1e-6, 5e-10, 0.5, 1e-6);
  std::printf("t_c = 1e-6 s, e = 0.5: COR %.5f at 20 steps per contact, %.5f at 2000\n", safe, resolved);
  EXPECT_NEAR(resolved, 0.5, 0.005 * 0.5);
  EXPECT_NEAR(safe, 0.5, 0.05 * 0.5);
}

TEST(StressContact, RestitutionNearZeroIsTheAnalyticContact) {
  // e = 0.01 (ln e = -4.6: a contact damped nearly to critical). 2000 steps per contact so
  // that the onset within a step does not matter (as tests/engine/dem/world checks 0.1..0.9
  // to 0.5 %). Tolerance 2 % of e: the rebound is 1 % of the impact speed, so the onset's
  // O(dt / t_c) share of the impulse weighs 100 times more relative to it.
  const double cor = ReboundRatio(0.01, 5e-4, 2.5e-7, 0.5, 1e-5);
  std::printf("e = 0.01: measured COR %.6f\n", cor);
  EXPECT_GT(cor, 0.0) << "it must leave the wall";
  EXPECT_NEAR(cor, 0.01, 0.02 * 0.01);
}

TEST(StressContact, RestitutionNearOneIsTheAnalyticContact) {
  // e = 0.99: nearly elastic. Tolerance 0.1 % of e at 2000 steps per contact; the energy
  // may not grow (checked in ReboundRatio), the speed may not exceed the impact speed.
  const double cor = ReboundRatio(0.99, 5e-4, 2.5e-7, 0.5, 1e-5);
  std::printf("e = 0.99: measured COR %.6f\n", cor);
  EXPECT_NEAR(cor, 0.99, 0.001 * 0.99);
}

TEST(StressContact, RollingFrictionAtVanishingSpinStopsWithoutReversing) {
  // A sphere rolling at 1 mm/s (omega = v / r = 0.44 rad/s) on a floor with constant-torque
  // rolling resistance mu_r = 0.01: rolling without slip, the torque decelerates it at
  // a = mu_r g / 1.4 (5/7 mu_r g), so it stops after t = v0 / a = 14.3 ms. Tolerance on the
  // stop time 10 %: the first ~1 ms the normal contact settles from a 0.1 um drop.
  //
  // The model chatters at omega -> 0 unless capped (PHYSICS.md §3): the torque would flip
  // omega every step. What may remain after the stop is the tangential spring giving back
  // the force it held (at most mu_r m g): an elastic recoil at the contact's tangential
  // frequency w_t = sqrt(k_t / m_eff), m_eff = 2/7 m (rolling sphere), of speed at most
  // mu_r m g / sqrt(k_t m_eff), which the rolling torque then damps. Checked: no two sign
  // changes of omega closer than 5 steps (a recoil period is ~50), the recoil below its
  // bound, and its energy in the last 10 ms below that in the first 10 ms after the stop.
  const double e = 0.2, mu_r = 0.01, dt = 1e-5;
  DemModelConfig c = SphereConfig(e, 0.5, mu_r, dt);
  c.walls.plates = {HorizontalFloor(0.1)};
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  const double v0 = 1e-3, m = c.shapes[0].mass;
  ASSERT_TRUE(AddSphere(&world, {0, 0, kRadius + 1e-7}, {v0, 0, 0}, {0, v0 / kRadius, 0}).ok());
  StabilityLog log;
  double stop_time = NAN, recoil = 0.0, early_ke = 0.0, late_ke = 0.0, last_w = 0.0;
  long long last_flip = -1000, closest_flips = 1000000;
  const long long steps = 6000;
  auto above = [](const Eigen::Vector3d& x) { return x.z() > 0.9 * kRadius; };
  ASSERT_TRUE(StepChecked(&world, steps, &log, above, [&] {
    const DemState& s = world.state();
    const double v = s.velocity[0].x(), w = s.body_rate[0].y();
    if (std::isnan(stop_time) && v <= 0.0) stop_time = s.time;
    if (!std::isnan(stop_time)) {
      recoil = std::max(recoil, std::abs(v));
      if (w * last_w < 0.0) {
        closest_flips = std::min(closest_flips, log.steps - last_flip);
        last_flip = log.steps;
      }
      const double ke = world.KineticEnergy();
      if (s.time < stop_time + 0.01) early_ke = std::max(early_ke, ke);
      if (log.steps > steps - 1000) late_ke = std::max(late_ke, ke);
    }
    last_w = w;
  }));
  const double t_exact = v0 / (mu_r * kG / 1.4);
  const double k_t = m * (std::pow(std::numbers::pi, 2) + std::pow(std::log(e), 2)) / std::pow(c.contact_time, 2) *
                     2.0 * (1.0 - 0.25) / (2.0 - 0.25);
  const double recoil_bound = mu_r * m * kG / std::sqrt(k_t * 2.0 / 7.0 * m);
  std::printf("omega -> 0: stop at %.5f s (exact %.5f s); recoil %.3g m/s (bound %.3g); closest omega sign changes "
              "%lld steps apart; kinetic energy %.3g J early, %.3g J late after the stop\n",
              stop_time, t_exact, recoil, recoil_bound, closest_flips, early_ke, late_ke);
  ASSERT_FALSE(std::isnan(stop_time)) << "it never stopped";
  EXPECT_NEAR(stop_time, t_exact, 0.1 * t_exact);
  EXPECT_LT(recoil, recoil_bound);
  EXPECT_GE(closest_flips, 5) << "omega chatters";
  EXPECT_LE(late_ke, early_ke) << "energy came back after the stop";
}

TEST(StressContact, SpheresExactlyOnANeighbourCellBoundaryCollide) {
  // The Verlet grid starts at the lowest centre with cells of 2 r_max + skin (5 mm here):
  // sphere B sits exactly on the boundary between cells 0 and 1 (x = 5 mm), sphere C on
  // the next (x = 10 mm); A runs into B at 0.5 m/s, no gravity. Head-on between equal
  // masses with COR e: B leaves at (1 + e)/2 v and A keeps (1 - e)/2 v; B then hits C.
  // Momentum is conserved to round-off; the COR to 0.5 % (2000 steps per contact).
  const double e = 0.5, v = 0.5, cell = 2.0 * kRadius + 0.5e-3;
  DemModelConfig c = SphereConfig(e, 0.0, 0.0, 2.5e-7);
  c.gravity.setZero();
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  ASSERT_TRUE(AddSphere(&world, {0, 0, 0}, {v, 0, 0}).ok());
  ASSERT_TRUE(AddSphere(&world, {cell, 0, 0}, Eigen::Vector3d::Zero()).ok());
  ASSERT_TRUE(AddSphere(&world, {2 * cell, 0, 0}, Eigen::Vector3d::Zero()).ok());
  StabilityLog log;
  bool touched = false;
  auto apart = [&](const Eigen::Vector3d&) {
    const auto& x = world.state().position;
    return x[1].x() - x[0].x() > kRadius && x[2].x() - x[1].x() > kRadius;  // nobody passes through
  };
  // Until A-B has happened and ended (B is then on its way to C).
  while (log.steps < 20000 && !(touched && world.contact_count() == 0)) {
    ASSERT_TRUE(StepChecked(&world, 1, &log, apart));
    touched |= world.contact_count() > 0;
  }
  ASSERT_TRUE(touched) << "the contact across the cell boundary was never found";
  const auto& u = world.state().velocity;
  std::printf("cell boundary: A %.6f, B %.6f m/s (exact %.6f, %.6f)\n", u[0].x(), u[1].x(), (1 - e) / 2 * v,
              (1 + e) / 2 * v);
  EXPECT_NEAR(u[0].x() + u[1].x() + u[2].x(), v, 1e-12);
  EXPECT_NEAR(u[1].x(), (1 + e) / 2 * v, 0.005 * (1 + e) / 2 * v);
  // And on through the next boundary: B reaches C.
  ASSERT_TRUE(StepChecked(&world, 20000, &log, apart));
  EXPECT_GT(world.state().velocity[2].x(), 0.0) << "B never reached C across the next boundary";
  EXPECT_NEAR(u[0].x() + u[1].x() + u[2].x(), v, 1e-12);
}

TEST(StressContact, SphereExactlyOnAPlateEdgeAndCornerBounces) {
  // Centres exactly above the floor plate's edge (x = half) and its corner (x = y = half):
  // the closest plate point is the edge (corner), straight below the centre, so the contact
  // normal is +z and the sphere bounces straight up with the COR (0.5 % at 2000 steps per
  // contact). No NaN from the degenerate closest-point case.
  const double e = 0.7, v = 0.5, half = 0.05;
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(half, 0, 0), Eigen::Vector3d(half, half, 0)}) {
    DemModelConfig c = SphereConfig(e, 0.3, 0.0, 2.5e-7);
    c.gravity.setZero();
    c.walls.plates = {HorizontalFloor(half)};
    DemModel model;
    ASSERT_TRUE(DemModel::Build(c, &model).ok());
    DemWorld world(model);
    ASSERT_TRUE(AddSphere(&world, at + Eigen::Vector3d(0, 0, kRadius + 1e-5), {0, 0, -v}).ok());
    StabilityLog log;
    bool touched = false;
    auto above = [](const Eigen::Vector3d& x) { return x.z() > 0.5 * kRadius; };
    while (log.steps < 20000 && !(touched && world.contact_count() == 0)) {
      ASSERT_TRUE(StepChecked(&world, 1, &log, above));
      touched |= world.contact_count() > 0;
    }
    ASSERT_TRUE(touched) << "edge contact at (" << at.transpose() << ") never found";
    const Eigen::Vector3d u = world.state().velocity[0];
    std::printf("plate edge at (%g, %g): rebound %.6f m/s (exact %.6f), sideways %.3g m/s\n", at.x(), at.y(), u.z(),
                e * v, u.head<2>().norm());
    EXPECT_NEAR(u.z(), e * v, 0.005 * e * v);
    EXPECT_LT(u.head<2>().norm(), 1e-9) << "the edge normal must be straight up";
  }
}

}  // namespace
}  // namespace sorter::engine::dem::stress
