// The run-time runaway guard (dem_world.h, "Run-time guards"): a scene that diverges is
// stopped with kNumerical naming the simulated time, the clump, the measured value, the
// bound and the likely cause; sound scenes at the edge of the allowed step never trip it.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/engine/stress/stress_world.h"

namespace sorter::engine::dem::stress {
namespace {

// A column of spheres resting on a floor, with no step check left (min_steps_per_contact
// 1) and a step of `steps_per_contact` per contact time.
EngineError RunColumn(double steps_per_contact, long long steps, double* last_time) {
  DemModelConfig c = SphereConfig(0.9, 0.3, 0.0, 5e-4 / steps_per_contact);
  c.min_steps_per_contact = 1.0;
  c.walls.plates = {HorizontalFloor(0.05)};
  // No domain: a sphere shot out must not be removed as lost before the guard looks.
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(AddSphere(&world, {0, 0, kRadius + 1e-4 + k * (2 * kRadius + 1e-4)}, {0, 0, 0}).ok());
  EngineError e;
  for (long long k = 0; k < steps && e.ok(); ++k) e = world.Step();
  *last_time = world.state().time;
  return e;
}

TEST(StressGuard, ADivergingColumnStopsNamingTimeClumpAndCause) {
  // 1.2 steps per contact: velocity Verlet on a spring is unstable above omega dt = 2,
  // i.e. below pi / 2 steps per contact; the column's energy grows by a factor per contact.
  double t = 0.0;
  const EngineError e = RunColumn(1.2, 200000, &t);
  std::printf("guard: stopped at t = %.4f s: %s\n", t, e.message.c_str());
  ASSERT_EQ(e.kind, EngineErrorKind::kNumerical) << "the guard never fired (t = " << t << " s)";
  EXPECT_NE(e.message.find("t = "), std::string::npos);
  EXPECT_NE(e.message.find("clump "), std::string::npos);
  EXPECT_NE(e.message.find("too large for the contact stiffness"), std::string::npos);
  EXPECT_LT(t, 1.0) << "caught late";
}

TEST(StressGuard, AStableColumnAtTheStepLimitNeverTripsIt) {
  // The same column at the engine's floor of 20 steps per contact settles: no alarm over
  // 1 s (the energy of a closed scene only falls).
  double t = 0.0;
  const EngineError e = RunColumn(20.0, 40000, &t);
  EXPECT_TRUE(e.ok()) << e.message;
}

}  // namespace
}  // namespace sorter::engine::dem::stress
