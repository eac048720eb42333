// The error budget's discretisation part (flight_recheck.h): a sample of particles flown
// again alone at the run's step and at half of it. At 2.5e-5 s a free flight through the
// jets is resolved far better than a container opening needs, so halving the step should
// move the opening crossings by about one step's travel (v dt ~ 0.05 mm at 2 m/s; the
// crossing is taken at the first step past the opening), and change almost no fate.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/same_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

SortingRunResult RunOnce(const SortingRunConfig& c) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  return r;
}

TEST(SortingErrorBudget, HalvingAFineStepMovesCrossingsBySubMillimetresAndFewFates) {
  SortingRunConfig c = testing::NarrowBeltConfig(0.5);
  c.model = SortingModelKind::kIdealConstantVelocity;
  c.duration = 1.3;  // ~0.8 s of fates: some 20 particles land after the warm-up
  c.recheck_sample = 16;
  const SortingRunResult r = RunOnce(c);
  const SortingErrorBudget& b = r.error_budget;
  std::printf("sampled %d, fate changes %d (%.3f [%.3f, %.3f]), crossing shift mean %.3g max %.3g m, "
              "interaction changes %d, %.2f s\n",
              b.sampled, b.fate_changes, b.fate_change_share, b.fate_change_lo, b.fate_change_hi,
              b.mean_crossing_shift, b.max_crossing_shift, b.interaction_changes, b.wall_time_seconds);
  ASSERT_EQ(b.sampled, 16);
  EXPECT_LE(b.fate_changes, 1);
  EXPECT_LE(b.fate_change_lo, b.fate_change_share);
  EXPECT_GE(b.fate_change_hi, b.fate_change_share);
  ASSERT_TRUE(std::isfinite(b.mean_crossing_shift));
  // Ten times one step's travel at 2 m/s.
  EXPECT_LT(b.max_crossing_shift, 0.5e-3);
  // A sparse feed: alone or in the stream, most particles fly the same way.
  EXPECT_LE(b.interaction_changes, 4);
  EXPECT_GT(b.wall_time_seconds, 0.0);
}

TEST(SortingErrorBudget, TheRecheckLeavesTheRunAlone) {
  SortingRunConfig c = testing::NarrowBeltConfig(0.5);
  c.model = SortingModelKind::kIdealConstantVelocity;
  c.recheck_sample = 8;
  const SortingRunResult with = RunOnce(c);
  c.recheck_sample = 0;
  const SortingRunResult without = RunOnce(c);
  EXPECT_GT(with.error_budget.sampled, 0);
  EXPECT_EQ(without.error_budget.sampled, 0);
  EXPECT_TRUE(std::isnan(without.error_budget.fate_change_share));
  testing::ExpectSameRun(with, without);
}

}  // namespace
}  // namespace sorter::engine::sorting
