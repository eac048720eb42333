// Seed §6.3 (PHYSICS.md §8): on a pure reject stream the line scan's TNR falls as the belt gets
// faster (≈ 90 % at 1.9 m/s to ≈ 30 % at 2.9 m/s in the seed), because it predicts with one
// mean velocity and no lateral motion while the particles' slip and spread grow with belt
// velocity. A test that would have noticed a model in which it did not: five velocities on
// the scaled run of sorting_trend_test.cc, judged by rank correlation (never strict
// monotonicity: one seeded run per velocity scatters) and by the ends' intervals.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "engine/sorting/run/sorting_run.h"
#include "tests/common/rank_correlation.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

using sorter::testing::Spearman;

TEST(SortingVelocityTrend, LineScanTnrFallsWithBeltVelocity) {
  const std::vector<double> velocities{0.9, 1.5, 2.0, 2.5, 2.9};
  std::vector<double> tnr, lo, hi;
  for (double v : velocities) {
    SortingRunConfig c = testing::TestSortingConfig(v, 1.0);
    c.geometry.belt_width = 0.04;
    c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
    c.mass_flow = 0.04;
    c.duration = 1.3;
    c.warmup = 0.6;
    c.seed = 11;
    c.model = SortingModelKind::kLineScan;
    SortingRunResult r;
    const EngineError e = RunSorting(c, NullObserver(), &r);
    ASSERT_TRUE(e.ok()) << e.message;
    const RateRow* reject = nullptr;
    for (const RateRow& row : r.rates) {
      if (row.particle_class == "reject") reject = &row;
    }
    ASSERT_NE(reject, nullptr);
    ASSERT_GE(reject->with_fate, 30) << "at " << v << " m/s";
    std::printf("line scan %.1f m/s: TNR %.3f [%.3f, %.3f] n=%lld, activations %lld, wall %.1f s\n", v,
                reject->rate, reject->rate_lo, reject->rate_hi, reject->with_fate, r.summary.activations,
                r.summary.wall_time_seconds);
    tnr.push_back(reject->rate);
    lo.push_back(reject->rate_lo);
    hi.push_back(reject->rate_hi);
  }
  // At most two adjacent pairs out of order among five (rho = -0.8; the one-sided 5 %
  // critical value for n = 5 is 0.9, 10 % is 0.8: one seeded GA arrangement per velocity
  // scatters), and the fastest belt is significantly worse than the slowest: their 95 %
  // intervals do not overlap.
  EXPECT_LE(Spearman(velocities, tnr), -0.8 + 1e-9);
  EXPECT_LT(hi.back(), lo.front());
}

}  // namespace
}  // namespace sorter::engine::sorting
