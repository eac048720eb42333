// Stress cases of the jets (issue 5): the lightest particle with the largest projection
// area in the strongest jet at 1e-4 s and 1e-5 s (the drag relaxation never overshoots the
// air), and 2000 clumps inside the jet region at once (the forcing stays bounded, nothing
// goes non-finite, no clump is ever faster than the air that drives it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "engine/fluid/analytic_twin_jet_field.h"
#include "engine/fluid/drag_relaxation.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/sorting/run/jet_drag_forcing.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine {
namespace {

// The strongest jet the service allows: supply pressure at its upper limit, 2e6 Pa gauge
// (server/scenario_validation.cc, (0, 2e6]).
TwinJetConfig StrongestJet() {
  TwinJetConfig j;
  j.supply_pressure_gauge = 2e6;
  return j;
}

struct JetFlight {
  double max_speed = 0.0;          // m/s
  double exit_speed = 0.0;         // m/s, on leaving the field
  bool overshoot = false;
  long long steps = 0;
};

// Flies from rest on the jet axis at s = 1 mm through the field (no gravity: the jet's
// own frame), DragStep each step; records whether any step carries a velocity component
// past the air's.
JetFlight FlyThroughTheJet(const fluid::AnalyticTwinJetField& field, double dt) {
  // The worst case of seed Tab. 3 in one particle: the lightest mass (1.2e-5 kg, brick)
  // with the largest projection area (8.6e-5 m^2, brick): the shortest relaxation time.
  const double mass = 1.2e-5, area = 8.6e-5, density = 2541.0;
  const double d_eq = std::cbrt(6.0 * mass / (std::numbers::pi * density));
  const fluid::DragShape shape{mass, d_eq, 0.5};
  JetFlight f;
  Eigen::Vector3d x(1e-3, 0, 0), v = Eigen::Vector3d::Zero(), u;
  while (field.Velocity(x, &u) && f.steps < 1000000) {
    const fluid::DragStepResult r = fluid::DragStep(shape, area, 0.3, v, u, dt, fluid::AirProperties{});
    for (int i = 0; i < 3; ++i) f.overshoot |= (r.velocity[i] - u[i]) * (v[i] - u[i]) < 0.0;
    f.overshoot |= !r.velocity.allFinite();
    v = r.velocity;
    x += dt * v;
    f.max_speed = std::max(f.max_speed, v.norm());
    ++f.steps;
  }
  f.exit_speed = v.norm();
  return f;
}

TEST(StressJet, LightestLargestParticleInTheStrongestJetNeverOvershootsTheAir) {
  std::shared_ptr<const fluid::AnalyticTwinJetField> field;
  ASSERT_TRUE(fluid::AnalyticTwinJetField::Create(StrongestJet(), &field).ok());
  const double u0 = field->jet().exit_velocity();
  // At 2e6 Pa the momentum-equivalent source blows 584 m/s from 6 mm: the particle crosses
  // the 10 cm field in a third of a millisecond, 3 steps of 1e-4 s.
  const JetFlight crude = FlyThroughTheJet(*field, 1e-4), coarse = FlyThroughTheJet(*field, 1e-5),
                  fine = FlyThroughTheJet(*field, 1e-6);
  std::printf("strongest jet u0 = %.1f m/s: exit speed %.2f m/s at 1e-4 s (%lld steps), %.2f m/s at 1e-5 s "
              "(%lld steps), %.2f m/s at 1e-6 s (%lld steps); largest speeds %.2f, %.2f, %.2f m/s\n",
              u0, crude.exit_speed, crude.steps, coarse.exit_speed, coarse.steps, fine.exit_speed, fine.steps,
              crude.max_speed, coarse.max_speed, fine.max_speed);
  for (const JetFlight* f : {&crude, &coarse, &fine}) {
    EXPECT_FALSE(f->overshoot) << "a step carried the particle past the air velocity";
    EXPECT_LE(f->max_speed, u0) << "faster than the fastest air";
    EXPECT_GT(f->exit_speed, 0.0);
  }
  // The same flight at the DEM's steps: the relaxation's only error is k frozen over a step
  // (first order); 1e-5 s against 1e-6 s to 5 % on the exit speed, and the error shrinks
  // with the step (1e-4 s against 1e-6 s is worse).
  EXPECT_NEAR(coarse.exit_speed, fine.exit_speed, 0.05 * fine.exit_speed);
  EXPECT_GT(std::abs(crude.exit_speed - fine.exit_speed), std::abs(coarse.exit_speed - fine.exit_speed));
}

TEST(StressJet, TwoThousandClumpsInsideTheJetRegionAtOnce) {
  using sorting::JetDragForcing;
  const sorting::SortingRunConfig config = sorting::testing::TestSortingConfig(1.1);
  const sorting::SortingShapes shapes = sorting::BuildSortingShapes(config);
  // The lightest template: the most jet-sensitive, and the smallest, so that most fit.
  int lightest = 0;
  for (size_t s = 0; s < shapes.shapes.size(); ++s)
    if (shapes.mass_of_shape[s] < shapes.mass_of_shape[lightest]) lightest = static_cast<int>(s);
  dem::DemModelConfig mc;
  mc.materials = shapes.codes;
  mc.shapes = shapes.shapes;
  mc.pairs = SeedMaterialPairTable();
  mc.time_step = 1e-5;
  dem::DemModel model;
  ASSERT_TRUE(dem::DemModel::Build(mc, &model).ok());

  std::shared_ptr<const fluid::AnalyticTwinJetField> field;
  ASSERT_TRUE(fluid::AnalyticTwinJetField::Create(StrongestJet(), &field).ok());
  const fluid::NozzleBar bar(fluid::NozzleBarConfig{}, field);
  JetDragForcing drag(shapes, fluid::AirProperties{}, sorting::DragAreaKind::kProjection);
  drag.SetBar(&bar);
  drag.SetValves(nullptr, /*permanently_open=*/true);
  dem::DemWorld world(model);
  world.AddForcing(&drag);

  // A lattice over the bar's coupling box, kept where the open bar blows: 2000 clumps.
  double reach = 0.0;
  const dem::ClumpShape& shape = shapes.shapes[lightest];
  for (size_t k = 0; k < shape.offsets.size(); ++k) reach = std::max(reach, shape.offsets[k].norm() + shape.radii[k]);
  const double pitch = 2.0 * reach * 1.01;
  const geometry::Aabb box = bar.CouplingBounds();
  const std::vector<double> open(bar.config().nozzle_count, 1.0);
  size_t placed = 0;
  Eigen::Vector3d u;
  for (double x = box.min.x(); x <= box.max.x() && placed < 2000; x += pitch)
    for (double z = box.min.z(); z <= box.max.z() && placed < 2000; z += pitch)
      for (double y = box.min.y(); y <= box.max.y() && placed < 2000; y += pitch) {
        if (!bar.AirVelocity({x, y, z}, open.data(), &u)) continue;
        placed += world.AddClump(lightest, {x, y, z}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                                 Eigen::Vector3d::Zero()).ok();
      }
  ASSERT_EQ(placed, 2000u) << "the jet region holds fewer clumps at this pitch";
  const double u0 = field->jet().exit_velocity(), g = model.config().gravity.norm();
  double max_speed = 0.0;
  long long coupled_first = 0;
  for (int k = 0; k < 300; ++k) {
    const EngineError e = world.Step();
    ASSERT_TRUE(e.ok()) << e.message;
    if (k == 0) coupled_first = drag.coupled_clump_steps();
    for (const Eigen::Vector3d& v : world.state().velocity) {
      ASSERT_TRUE(v.allFinite());
      max_speed = std::max(max_speed, v.norm());
    }
  }
  // Bounded: never faster than the fastest air plus what gravity added over the run (the
  // relaxation moves v toward u_f and never past it; contacts between clumps moving with
  // the same air exchange little).
  const double bound = u0 + g * world.state().time;
  std::printf("2000 clumps in the jet: %lld coupled in the first step, %zu left after %.4f s, largest speed "
              "%.2f m/s (bound %.2f m/s)\n",
              coupled_first, world.state().size(), world.state().time, max_speed, bound);
  EXPECT_EQ(coupled_first, 2000);
  EXPECT_LE(max_speed, bound);
  EXPECT_GT(max_speed, 1.0) << "the jet did act";
}

}  // namespace
}  // namespace sorter::engine
