// Shadow predictions on a scaled run (4 cm belt, as sorting_trend_test.cc): every model
// predicts the same particles, so the models are compared particle by particle (issue 18).
//   - At 2.9 m/s tracking's time error is smaller than line scan's, by a one-sided sign
//     test on the per-particle |time error| pairs at p < 0.01. Why a sign test: the pairs
//     remove the particle-to-particle spread, and the errors are far from normal (a few
//     collisions after detection give errors of several ms), which the sign test does not
//     mind: it needs only independent particles. p < 0.01 keeps the chance of a false
//     pass below 1 % while the ~100 pairs of a scaled run still resolve the difference.
//   - At 1.9 m/s tracking comes within a stated margin of ICV (the exact velocity at x_d).
//   - The shadows do not change the run: the firing model's fates and nozzle log are the
//     same with shadow predictions on and off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/same_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

SortingRunConfig Scaled(double v, SortingModelKind model) {
  SortingRunConfig c = testing::TestSortingConfig(v, 1.0);
  c.materials.erase(c.materials.begin());  // a pure reject stream, as the full-size study
  c.materials[0].mass_fraction = 1.0;
  c.geometry.belt_width = 0.04;
  c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
  c.mass_flow = 0.04;
  c.duration = 1.2;
  c.warmup = 0.6;
  c.seed = 7;
  c.recheck_sample = 0;
  c.model = model;
  return c;
}

SortingRunResult RunAndReport(const SortingRunConfig& c) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  std::printf("v=%.1f shadow predictions %s: wall %.2f s\n", c.geometry.belt_velocity, c.shadow_predictions ? "on" : "off",
              r.summary.wall_time_seconds);
  for (const PredictionSummaryRow& s : r.prediction_summary) {
    std::printf("v=%.1f %-24s n=%lld truth=%lld |dt| mean %.3f rms %.3f p95 %.3f ms, |dy| mean %.3f rms %.3f p95 "
                "%.3f mm, >pitch/2 %.3f\n",
                c.geometry.belt_velocity, s.model.c_str(), s.predictions, s.with_truth, s.mean_abs_time_error_ms,
                s.rms_time_error_ms, s.p95_abs_time_error_ms, s.mean_abs_y_error_mm, s.rms_y_error_mm,
                s.p95_abs_y_error_mm, s.y_error_over_half_pitch_share);
  }
  return r;
}

const PredictionSummaryRow& Summary(const SortingRunResult& r, const char* model) {
  for (const PredictionSummaryRow& s : r.prediction_summary) {
    if (s.model == model) return s;
  }
  ADD_FAILURE() << "no summary row for " << model;
  return r.prediction_summary.front();
}

// The first prediction of `model` per particle that crossed x_A: |time error| (s).
std::map<uint32_t, double> AbsTimeErrors(const SortingRunResult& r, const char* model) {
  std::map<uint32_t, double> out;
  for (const PredictionRow& p : r.predictions) {
    if (p.model == model && std::isfinite(p.time_error)) out.emplace(p.particle, std::abs(p.time_error));
  }
  return out;
}

// P(X >= k) for X ~ Binomial(n, 1/2): the one-sided sign test's p-value.
double SignTestP(int k, int n) {
  double p = 0.0;
  for (int i = k; i <= n; ++i) p += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                                             n * std::log(2.0));
  return p;
}

TEST(ShadowPredictionTrend, TrackingBeatsLineScanOnTheSameParticlesAt2_9) {
  // Line scan fires; tracking is evaluated in the shadow on the same particles.
  const SortingRunResult r = RunAndReport(Scaled(2.9, SortingModelKind::kLineScan));
  const std::map<uint32_t, double> ls = AbsTimeErrors(r, "line_scan");
  const std::map<uint32_t, double> tr = AbsTimeErrors(r, "tracking");
  int better = 0, pairs = 0;
  for (const auto& [id, e] : tr) {
    const auto it = ls.find(id);
    if (it == ls.end() || e == it->second) continue;  // unpaired, or a tie (none expected)
    ++pairs;
    if (e < it->second) ++better;
  }
  const double p = SignTestP(better, pairs);
  std::printf("sign test: tracking better on %d of %d particles, p = %.3g\n", better, pairs, p);
  ASSERT_GE(pairs, 40);
  EXPECT_LT(p, 0.01);
  EXPECT_LT(Summary(r, "tracking").rms_time_error_ms, Summary(r, "line_scan").rms_time_error_ms);
  EXPECT_LT(Summary(r, "tracking").rms_y_error_mm, Summary(r, "line_scan").rms_y_error_mm);
}

// Margins, from the full-size study at 1.9 m/s (issue 18: tracking 0.38 ms RMS, ICV 0.16,
// line scan 1.82; 0.6 % of tracking's y errors beyond half a pitch, as ICV's): tracking
// closes at least 70 % of line scan's gap to ICV in RMS time error, and its share of y
// errors beyond half a pitch (what decides a missed nozzle) is within 3 points of ICV's.
// Before the fix (q = 0.01 m^2/s^3, 0.5 mm assumed noise) it closed 40 % of the gap.
TEST(ShadowPredictionTrend, TrackingWithinMarginOfIcvAt1_9AndShadowsLeaveTheRunAlone) {
  SortingRunConfig c = Scaled(1.9, SortingModelKind::kLineScan);
  const SortingRunResult r = RunAndReport(c);
  const PredictionSummaryRow& ls = Summary(r, "line_scan");
  const PredictionSummaryRow& tr = Summary(r, "tracking");
  const PredictionSummaryRow& icv = Summary(r, "ideal_constant_velocity");
  ASSERT_GE(tr.with_truth, 40);
  EXPECT_LT(tr.rms_time_error_ms - icv.rms_time_error_ms, 0.3 * (ls.rms_time_error_ms - icv.rms_time_error_ms));
  EXPECT_LT(tr.y_error_over_half_pitch_share, icv.y_error_over_half_pitch_share + 0.03);
  EXPECT_LT(tr.never_tracked, 3);

  c.shadow_predictions = false;
  const SortingRunResult plain = RunAndReport(c);
  EXPECT_TRUE(plain.predictions.empty());
  EXPECT_TRUE(plain.prediction_summary.empty());
  testing::ExpectSameRun(r, plain);
}

}  // namespace
}  // namespace sorter::engine::sorting
