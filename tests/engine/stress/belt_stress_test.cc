// Stress cases of the belt (issue 5): the slowest and fastest belt speeds the API allows
// in practice, 0.1 and 6 m/s. Three spheres dropped onto a belt between two side walls:
// the middle one ends rolling without slip, its contact point at belt speed and its centre
// at 2/7 of it (angular momentum about the contact line is conserved through the sliding
// phase: v = V / (1 + m r^2 / I)); the outer two are thrown sideways into the walls (they
// keep rolling across at 5/7 of the throw and bounce between the walls). Nothing leaves
// through the belt or a side wall, and no clump is ever faster than the belt plus what it
// was thrown with.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/engine/stress/stress_world.h"

namespace sorter::engine::dem::stress {
namespace {

void DropOnBelt(double belt) {
  const double half_width = 0.01, mu = 0.56, lateral = 0.3, drop = 1e-3;  // mu: seed's particle-belt
  DemModelConfig c = SphereConfig(0.3, mu, 0.0, 1e-5);
  const double length = 20.0;  // m of belt ahead: never reached
  c.walls.plates = {
      HorizontalFloor(length, {belt, 0, 0}),
      // Side walls: thin two-sided sheets at y = -w (normal +y) and y = +w (normal -y).
      MakeWall(1, {0, -half_width, 0.025}, {0, 0, 1}, {1, 0, 0}, 0.025, length, geometry::PlateSides::kTwoSided),
      MakeWall(2, {0, half_width, 0.025}, {1, 0, 0}, {0, 0, 1}, length, 0.025, geometry::PlateSides::kTwoSided),
  };
  c.domain.min = {-length, -0.1, -0.1};
  c.domain.max = {length, 0.1, 0.2};
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  for (int k = 0; k < 3; ++k) {
    const double side = k == 1 ? 0.0 : (k == 0 ? -1.0 : 1.0);
    ASSERT_TRUE(AddSphere(&world, {0.02 * k, 0.0, kRadius + drop}, {0, side * lateral, 0}).ok());
  }
  // Sliding lasts 2 V / (7 mu g) (0.31 s at 6 m/s); run 1.5 times that plus the wall bounces.
  const long long steps = static_cast<long long>((1.5 * 2.0 * belt / (7.0 * mu * kG) + 0.05) / 1e-5);
  StabilityLog log;
  const double slack = 0.05 * kRadius;  // overlap a contact may take (|delta| / r < 1 %)
  auto inside = [&](const Eigen::Vector3d& x) {
    return x.z() > kRadius - slack && std::abs(x.y()) < half_width - kRadius + slack;
  };
  // The middle sphere (id 1, never thrown), averaged over the last 1000 steps (10 ms, ~20
  // periods of the tangential spring's undamped elastic oscillation, which the instant
  // values carry at the 1e-3 m/s level). Contact point velocity: v + omega x (-r z).
  Eigen::Vector3d mean_contact = Eigen::Vector3d::Zero();
  double mean_vx = 0.0;
  ASSERT_TRUE(StepChecked(&world, steps, &log, inside, [&] {
    if (log.steps <= steps - 1000) return;
    const DemState& s = world.state();
    mean_contact += (s.velocity[1] + s.body_rate[1].cross(Eigen::Vector3d(0, 0, -kRadius))) / 1000.0;
    mean_vx += s.velocity[1].x() / 1000.0;
  }));
  EXPECT_TRUE(world.removed().empty());
  EXPECT_EQ(world.state().size(), 3u);
  const double bound = belt + lateral + std::sqrt(2.0 * kG * drop);
  EXPECT_LE(log.max_speed, bound);
  const DemState& s = world.state();
  ASSERT_EQ(s.id[1], 1u);
  const double slip = (mean_contact - Eigen::Vector3d(belt, 0, 0)).norm();
  const double speed_error = std::abs(mean_vx / (2.0 / 7.0 * belt) - 1.0);
  std::printf("belt %.1f m/s, %lld steps: largest speed %.4g m/s (bound %.4g), contact slip %.3g m/s, "
              "|v / (2/7 V) - 1| = %.3g\n",
              belt, log.steps, log.max_speed, bound, slip, speed_error);
  // 1 %: the no-slip state is reached exactly up to the tangential spring's creep.
  EXPECT_LT(slip, 0.01 * belt);
  EXPECT_LT(speed_error, 0.01);
}

TEST(StressBelt, SlowBeltAt0p1MetresPerSecond) { DropOnBelt(0.1); }

TEST(StressBelt, FastBeltAt6MetresPerSecond) { DropOnBelt(6.0); }

}  // namespace
}  // namespace sorter::engine::dem::stress
