// The convergence run's subjects (issue 5, "Must show"): observed orders close to the
// integrators' formal ones where the solution is smooth, and an honest table where it is
// not (contacts). Each table is printed so that a failing run shows its numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "engine/adjust/seed_materials.h"
#include "engine/runs/convergence/convergence_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::convergence {
namespace {

void Print(const ConvergenceResult& r) {
  std::printf("%s: reference %s (uncertainty %.3g)\n", r.subject.c_str(), r.reference.c_str(),
              r.reference_uncertainty);
  for (const ConvergenceRow& row : r.rows) {
    std::printf("  %-14s %-32s dt=%-10.4g tol=%-8.2g value=%-14.10g error=%-10.4g wall=%-9.4g steps=%-9lld p=%.3f\n",
                row.quantity.c_str(), row.integrator.c_str(), row.time_step, row.tolerance, row.value, row.error,
                row.wall_time_seconds, row.steps, row.observed_order);
  }
  for (const ConvergenceOrderRow& o : r.orders) {
    std::printf("  order %-14s %-32s fitted=%.3f formal=%.1f rows=%d smooth=%d\n", o.quantity.c_str(),
                o.integrator.c_str(), o.fitted_order, o.formal_order, o.rows_fitted, o.smooth);
  }
}

const ConvergenceOrderRow* Order(const ConvergenceResult& r, const std::string& quantity,
                                 const std::string& integrator) {
  for (const ConvergenceOrderRow& o : r.orders) {
    if (o.quantity == quantity && o.integrator == integrator) return &o;
  }
  return nullptr;
}

TEST(Convergence, Flight2DOrdersMatchTheIntegrators) {
  ConvergenceConfig c;
  c.subject = Subject::kFlight2D;
  c.flight_2d.study.materials = SeedMaterials();
  WorkPrecisionConfig& wp = c.flight_2d.study.work_precision;
  wp.time_steps = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5};
  wp.tolerances = {1e-4, 1e-6, 1e-8};
  wp.timing_repeats = 1;
  ConvergenceResult r;
  const EngineError e = RunConvergence(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  Print(r);
  // Tolerances: the fit spans 16x in h where the asymptotic regime is not yet exact at the
  // coarse end (RK4's 1 ms step is ~1/10 of the jet crossing); +-0.5 for RK4, +-0.3 for
  // Heun and Euler (the figures), the event location must not spoil either.
  const ConvergenceOrderRow* rk4 = Order(r, "end_point", "rk4");
  const ConvergenceOrderRow* heun = Order(r, "end_point", "heun");
  const ConvergenceOrderRow* euler = Order(r, "end_point", "forward_euler");
  ASSERT_TRUE(rk4 && heun && euler);
  EXPECT_GE(rk4->rows_fitted, 3);
  EXPECT_NEAR(rk4->fitted_order, 4.0, 0.5);
  EXPECT_EQ(rk4->formal_order, 4.0);
  EXPECT_NEAR(heun->fitted_order, 2.0, 0.3);
  EXPECT_NEAR(euler->fitted_order, 1.0, 0.3);
  for (const ConvergenceRow& row : r.rows) {
    EXPECT_GT(row.wall_time_seconds, 0.0);
    EXPECT_GT(row.steps, 0);
  }
}

EjectionSubject Ejection() {
  EjectionSubject s;
  s.sorting = sorting::testing::TestSortingConfig(1.1);
  // The sonic source's jet (jet_source.h). The default momentum-equivalent source blows
  // twice the momentum: it throws this clump across the coupling region's edge at 7 m/s,
  // where the field's cutoff (1 % of the axis speed) is a jump in the force. A jump crossed
  // inside a step adds a first-order error whose constant depends on where in the step the
  // crossing falls, so four rungs no longer show the splitting's own order monotonically.
  // The splitting is what this measures.
  s.sorting.jet.source = JetSourceModel::kSonicAtAmbientDensity;
  s.material = 1;  // sand-lime brick
  s.flight_time = 0.06;
  s.time_steps = {2e-5, 1e-5, 5e-6, 2.5e-6};
  return s;
}

TEST(Convergence, EjectionConvergesAtTheSplittingsFirstOrder) {
  ConvergenceConfig c;
  c.subject = Subject::kEjection;
  c.ejection = Ejection();
  ConvergenceResult r;
  const EngineError e = RunConvergence(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  Print(r);
  for (const char* q : {"x_end", "z_end", "vx_end", "vz_end"}) {
    const ConvergenceOrderRow* o = Order(r, q, "velocity_verlet_drag_relaxation");
    ASSERT_NE(o, nullptr) << q;
    EXPECT_EQ(o->formal_order, 1.0) << q;
    EXPECT_GE(o->rows_fitted, 3) << q;
    // Tolerance 0.25: first order (the drag stage is a Lie splitting of the Verlet step);
    // the reference at the finest step / 8 biases the finest row's error by 1/7, which
    // lifts the fitted slope by at most ~0.1.
    EXPECT_NEAR(o->fitted_order, 1.0, 0.25) << q;
  }
}

// The control for the test above: with the bar moved out of the clump's reach the only
// force is gravity, for which velocity Verlet is exact, so every rung agrees with the
// reference to round-off (1e-12 m over 3000 to 24000 steps). The first order above is
// therefore the drag stage's, not the Verlet step's.
TEST(Convergence, EjectionWithoutTheJetIsExact) {
  ConvergenceConfig c;
  c.subject = Subject::kEjection;
  c.ejection = Ejection();
  c.ejection.sorting.arrangement.nozzle.x = 0.5;  // m: the clump flies 0.07 m in 60 ms
  ConvergenceResult r;
  const EngineError e = RunConvergence(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  Print(r);
  for (const ConvergenceRow& row : r.rows) EXPECT_LT(row.error, 1e-12) << row.quantity << " at " << row.time_step;
  EXPECT_EQ(r.orders.front().formal_order, 2.0);
}

TEST(Convergence, CollisionErrorShrinksWithTheStep) {
  for (CollisionGeometry g : {CollisionGeometry::kSphereSphere, CollisionGeometry::kSpherePlate}) {
    ConvergenceConfig c;
    c.subject = Subject::kCollision;
    c.collision.geometry = g;
    ConvergenceResult r;
    const EngineError e = RunConvergence(c, NullObserver(), &r);
    ASSERT_TRUE(e.ok()) << e.message;
    Print(r);
    ASSERT_EQ(r.rows.size(), c.collision.steps_per_contact.size());
    ASSERT_EQ(r.orders.size(), 1u);
    EXPECT_FALSE(r.orders[0].smooth);
    // Not smooth, so no order is asserted; what must hold: 32x finer steps give a COR at
    // least 4x closer to e (an order of at least 0.4 on average), and the finest within
    // 1 % of e (the contact tests' 0.5 % at 1000 steps, scaled to 320).
    EXPECT_LT(r.rows.back().error, 0.25 * r.rows.front().error);
    EXPECT_LT(r.rows.back().error, 0.01 * c.collision.restitution);
  }
}

}  // namespace
}  // namespace sorter::engine::convergence
