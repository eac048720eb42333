// The work-precision study of the flight integrators: observed orders against the
// theoretical ones, on the adjusted arrangement at 1.1 m/s.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "engine/adjust/adjustment_study.h"
#include "engine/adjust/seed_materials.h"

namespace sorter::engine {
namespace {

TEST(WorkPrecision, ObservedOrdersMatchTheIntegratorsOrders) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  c.belt_velocities = {1.1};
  c.ga.population = 60;
  c.ga.min_generations = 10;
  c.ga.max_generations = 15;
  c.work_precision.timing_repeats = 1;
  AdjustmentStudyResult r;
  ASSERT_TRUE(RunAdjustmentStudy(c, NullObserver(), &r).ok());
  const WorkPrecisionResult& wp = r.work_precision;
  EXPECT_LT(wp.reference_uncertainty, 1e-11);
  std::map<std::string, std::vector<const WorkPrecisionRow*>> by;
  int seed_rows = 0;
  for (const auto& row : wp.rows) {
    by[row.integrator].push_back(&row);
    seed_rows += row.seed_setting;
    EXPECT_GT(row.wall_time_seconds, 0.0);
    EXPECT_GT(row.steps, 0);
  }
  EXPECT_EQ(seed_rows, 1);
  // Asymptotic order from the two finest steps whose errors stand above round-off.
  auto fine_order = [&](const std::string& name) {
    const auto& rows = by[name];
    for (size_t k = rows.size(); k-- > 1;) {
      if (rows[k]->end_point_error > 1e-11 && std::isfinite(rows[k]->observed_order)) return rows[k]->observed_order;
    }
    return std::nan("");
  };
  // Tolerance 0.3: the event location (leaving the jet, crossing the opening) must not
  // spoil the order, which is what this checks.
  EXPECT_NEAR(fine_order("forward_euler"), 1.0, 0.3);
  EXPECT_NEAR(fine_order("heun"), 2.0, 0.3);
  EXPECT_NEAR(fine_order("rk4"), 4.0, 0.3);
  // Adaptive: a tighter tolerance costs more steps and gives a smaller error overall.
  const auto& dp = by["dopri45"];
  ASSERT_GE(dp.size(), 3u);
  EXPECT_LT(dp.back()->end_point_error, 1e-3 * dp.front()->end_point_error);
  EXPECT_GT(dp.back()->steps, dp.front()->steps);
  // The seed's Euler at 1e-4 s is within 0.2 mm of the converged end point, a few
  // percent of the 58.6 mm opening; RK4 at the default step is much closer still. The
  // default is the stable step of the envelope's lightest, largest particle (2e-4 s here,
  // DefaultTimeStep), so the row that stands for it is the coarsest ladder step at or below.
  double seed_error = 0.0;
  for (const auto* row : by["forward_euler"]) {
    if (row->seed_setting) {
      EXPECT_LT(row->end_point_error, 2e-4);
      seed_error = row->end_point_error;
    }
  }
  const double default_step = DefaultTimeStep(c);
  const WorkPrecisionRow* at_default = nullptr;
  for (const auto* row : by["rk4"]) {
    if (row->time_step <= default_step * (1 + 1e-12)) {
      at_default = row;
      break;
    }
  }
  ASSERT_NE(at_default, nullptr);
  EXPECT_LT(at_default->end_point_error, 1e-6);
  // RK4 at 1 ms, past that step's stability margin for the lightest, largest particle, is
  // still no worse than the seed's Euler at 0.1 ms.
  EXPECT_LT(by["rk4"].front()->end_point_error, seed_error);
}

}  // namespace
}  // namespace sorter::engine
