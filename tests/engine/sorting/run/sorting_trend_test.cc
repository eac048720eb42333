// The seed's sorting trends (PHYSICS.md §8) on a scaled run: a 4 cm wide belt, 1.2 s
// simulated with a 0.6 s warm-up, a few hundred particles per case, so that each case
// takes tens of seconds. Trends are asserted with their Wilson 95 % intervals, never by
// exact values (the study script runs the full-size cases; README "The sorting run").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

using testing::TestSortingConfig;

SortingRunConfig Scaled(double v, double reject_share, double mass_flow) {
  SortingRunConfig c = TestSortingConfig(v, reject_share);
  c.geometry.belt_width = 0.04;
  c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
  c.mass_flow = mass_flow;
  c.duration = 1.2;
  c.warmup = 0.6;
  c.seed = 7;
  return c;
}

const RateRow* Rates(const SortingRunResult& r, const char* cls) {
  for (const RateRow& row : r.rates) {
    if (row.particle_class == cls) return &row;
  }
  return nullptr;
}

SortingRunResult RunAndReport(const SortingRunConfig& c) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  const RateRow* rej = Rates(r, "reject");
  std::printf("v=%.2f model=%s valves=%s open=%d: inserted %lld, TNR %.3f [%.3f, %.3f] n=%lld lost %.3f, "
              "activations %lld narrowed %lld blocked %lld, wall %.1f s\n",
              c.geometry.belt_velocity, r.summary.model.c_str(), r.summary.valve_mode.c_str(),
              c.valves.permanently_open, r.summary.inserted, rej ? rej->rate : -1, rej ? rej->rate_lo : -1,
              rej ? rej->rate_hi : -1, rej ? rej->with_fate : 0, rej ? rej->lost_share : -1, r.summary.activations,
              r.summary.narrowed, r.summary.blocked, r.summary.wall_time_seconds);
  return r;
}

// Seed §6.1: with a permanently open nozzle nearly all reject particles are ejected.
TEST(SortingTrend, PermanentlyOpenNozzleEjectsNearlyAllRejects) {
  SortingRunConfig c = Scaled(1.1, 1.0, 0.03);
  c.duration = 2.0;
  c.valves.permanently_open = true;
  const SortingRunResult r = RunAndReport(c);
  const RateRow* rej = Rates(r, "reject");
  ASSERT_NE(rej, nullptr);
  ASSERT_GE(rej->with_fate, 30);
  EXPECT_GT(rej->rate_lo, 0.8);
}

// Seed §6.3: pulsed tracking on a pure reject stream ejects most particles; lagged valves
// narrow windows and activate less often than instantaneous ones at the same flow.
TEST(SortingTrend, LaggedValvesNarrowAndActivateLessThanInstantaneous) {
  SortingRunConfig c = Scaled(1.1, 1.0, 0.04);
  c.model = SortingModelKind::kTracking;
  const SortingRunResult instant = RunAndReport(c);
  c.valves.mode = ValveMode::kLagged;
  const SortingRunResult lagged = RunAndReport(c);
  const RateRow* ri = Rates(instant, "reject");
  ASSERT_NE(ri, nullptr);
  EXPECT_GT(ri->rate_lo, 0.5);
  EXPECT_GT(lagged.summary.narrowed + lagged.summary.blocked, 0);
  EXPECT_EQ(instant.summary.narrowed + instant.summary.blocked, 0);
  EXPECT_GE(instant.summary.activations, lagged.summary.activations);
}

// The lagged_overlap option reaches the run's valves: on the same feed, merging
// overlapping windows (the option) blocks fewer commands than narrow/block (PHYSICS.md §5,
// the default) and logs merges, which narrow/block never does.
TEST(SortingTrend, LaggedMergingBlocksLessThanNarrowBlock) {
  SortingRunConfig c = Scaled(1.1, 1.0, 0.04);
  c.model = SortingModelKind::kTracking;
  c.valves.mode = ValveMode::kLagged;
  const SortingRunResult narrow = RunAndReport(c);
  c.valves.lagged_overlap = LaggedOverlap::kMerge;
  const SortingRunResult merge = RunAndReport(c);
  std::printf("lagged narrow: merged %lld; lagged merge: merged %lld\n", narrow.summary.merged, merge.summary.merged);
  EXPECT_EQ(narrow.summary.merged, 0);
  EXPECT_GT(merge.summary.merged, 0);
  EXPECT_LT(merge.summary.blocked, narrow.summary.blocked);
}

// Seed §6.4: with lagged valves TNR falls as the reject mass flow grows, and the share of
// narrowed or blocked windows grows with it (point estimates of one seeded run each; the
// intervals are printed).
TEST(SortingTrend, LaggedTnrFallsWithRejectFlow) {
  SortingRunConfig c = Scaled(1.1, 1.0, 0.015);
  c.model = SortingModelKind::kTracking;
  c.valves.mode = ValveMode::kLagged;
  c.duration = 2.0;
  const SortingRunResult low = RunAndReport(c);
  c.mass_flow = 0.06;
  c.duration = 1.2;
  const SortingRunResult high = RunAndReport(c);
  const RateRow* rl = Rates(low, "reject");
  const RateRow* rh = Rates(high, "reject");
  ASSERT_NE(rl, nullptr);
  ASSERT_NE(rh, nullptr);
  EXPECT_GT(rl->rate, rh->rate);
  const auto hindered = [](const SortingRunResult& r) {
    return static_cast<double>(r.summary.narrowed + r.summary.blocked) /
           static_cast<double>(std::max<long long>(1, r.summary.activations + r.summary.blocked));
  };
  EXPECT_GT(hindered(high), hindered(low));
}

// Seed §6.3 at high velocity: tracking is at least as good as the line scan, ICV at least
// as good as tracking (within the sum of the intervals' half-widths: the ordering the
// seed reports is a few per cent, the scaled run's intervals are wider).
TEST(SortingTrend, TrackingBeatsLineScanAndIcvBeatsTrackingAtHighVelocity) {
  SortingRunConfig c = Scaled(2.5, 1.0, 0.04);
  double tnr[3], half[3];
  const SortingModelKind models[3] = {SortingModelKind::kLineScan, SortingModelKind::kTracking,
                                      SortingModelKind::kIdealConstantVelocity};
  for (int m = 0; m < 3; ++m) {
    c.model = models[m];
    const SortingRunResult r = RunAndReport(c);
    const RateRow* row = Rates(r, "reject");
    ASSERT_NE(row, nullptr);
    ASSERT_GE(row->with_fate, 30);
    tnr[m] = row->rate;
    half[m] = 0.5 * (row->rate_hi - row->rate_lo);
  }
  EXPECT_GE(tnr[1] + half[1] + half[0], tnr[0]);
  EXPECT_GE(tnr[2] + half[2] + half[1], tnr[1]);
}

}  // namespace
}  // namespace sorter::engine::sorting
