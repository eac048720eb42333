// The sorting run's step profile (sorting_config.h, StageTimeRow): the DEM stages in step
// order, the sorter's stages inside the step's control stage, the optimisation and the
// rest; each row's time is non-negative, the rows add up to the run's wall time (the
// `other` row is the remainder, so the sum is exact unless the stages overran it), the
// sorter's stages really ran (fates every step, actuation when valves fired), and the
// summary carries the peak scene size and the Verlet list builds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

TEST(SortingStepProfile, StagesInStepOrderAddUpToTheWallTime) {
  SortingRunConfig c = testing::NarrowBeltConfig(0.5);
  c.model = SortingModelKind::kTracking;
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_FALSE(r.nozzle_log.empty());

  const std::vector<std::string> expected = {"insert", "integrate_first_half", "neighbours", "contacts",
                                             "integrate_second_half", "forcing", "remove", "control.sense",
                                             "control.actuate", "control.fates", "control.other", "optimise", "other"};
  ASSERT_EQ(r.step_profile.size(), expected.size());
  double sum = 0.0;
  for (size_t k = 0; k < expected.size(); ++k) {
    const StageTimeRow& row = r.step_profile[k];
    EXPECT_EQ(row.stage, expected[k]);
    EXPECT_GE(row.seconds, 0.0) << row.stage;
    EXPECT_NEAR(row.share, row.seconds / r.summary.wall_time_seconds, 1e-12) << row.stage;
    if (row.stage == "optimise" || row.stage == "other") {
      EXPECT_TRUE(std::isnan(row.per_step_us)) << row.stage;
    } else {
      EXPECT_NEAR(row.per_step_us, 1e6 * row.seconds / static_cast<double>(r.summary.steps), 1e-9) << row.stage;
    }
    sum += row.seconds;
  }
  EXPECT_NEAR(sum, r.summary.wall_time_seconds, 1e-9 * r.summary.wall_time_seconds + 1e-12);
  auto seconds = [&](const std::string& name) {
    for (const StageTimeRow& row : r.step_profile) {
      if (row.stage == name) return row.seconds;
    }
    return -1.0;
  };
  EXPECT_GT(seconds("contacts"), 0.0);
  EXPECT_GT(seconds("control.fates"), 0.0);
  EXPECT_GT(seconds("control.sense"), 0.0);
  EXPECT_GT(seconds("control.actuate"), 0.0);  // valves were commanded
  EXPECT_GT(seconds("forcing"), 0.0);          // and the jets blew

  EXPECT_GT(r.summary.peak_clumps, 0);
  EXPECT_GE(r.summary.peak_spheres, r.summary.peak_clumps);
  EXPECT_GT(r.summary.neighbour_rebuilds, 0);
  EXPECT_LE(r.summary.neighbour_rebuilds, r.summary.steps);
  // The library's multi-sphere clumps with the linear law: the fused clump kernel, the path
  // scripts/bench_clumps_vs_lammps.sh measures.
  EXPECT_EQ(r.summary.dem_kernel, "fused_clumps");
}

}  // namespace
}  // namespace sorter::engine::sorting
