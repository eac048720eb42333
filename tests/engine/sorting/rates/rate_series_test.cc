// The running estimates: one sample per interval of simulated time with the counts at
// that time, widths that shrink as fates accumulate, at most one sample per call, the
// stop when every present class is counted and narrow enough, and the refusals.
#include "engine/sorting/rates/rate_series.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace sorter::engine::sorting {
namespace {

RateSeries MakeSeries(double interval, long long min_fates = 10) {
  RateSeries s;
  const EngineError e = RateSeries::Build(RateSeriesConfig{interval, min_fates}, &s);
  EXPECT_TRUE(e.ok()) << e.message;
  return s;
}

// Step k (time k * 0.01 s): reject particle k lands in the reject container, or is lost
// when k is a multiple of 5; on even steps an accept particle lands in the accept container.
void RecordStep(FateCounter* c, int k) {
  const uint32_t id = static_cast<uint32_t>(k);
  ASSERT_TRUE(c->Record(id, ParticleClass::kReject, k % 5 == 0 ? Fate::kLost : Fate::kRejectContainer, 1e-3, 0.01 * k).ok());
  if (k % 2 == 0) {
    ASSERT_TRUE(c->Record(100000 + id, ParticleClass::kAccept, Fate::kAcceptContainer, 1e-3, 0.01 * k).ok());
  }
}

TEST(RateSeries, SamplesEveryIntervalWithTheCountsOfThatTime) {
  const double dt = 0.01, interval = 0.1;
  RateSeries series = MakeSeries(interval);
  FateCounter c;
  int sampled = 0;
  for (int k = 1; k <= 100; ++k) {
    RecordStep(&c, k);
    if (series.Observe(k * dt, c.tally())) ++sampled;
  }
  ASSERT_EQ(sampled, 10);
  ASSERT_EQ(series.samples().size(), 10u);
  for (size_t j = 0; j < series.samples().size(); ++j) {
    const RateSample& s = series.samples()[j];
    const double due = static_cast<double>(j + 1) * interval;
    // Taken at the first step at or after the multiple (rounding of k * dt may put it one
    // step late, never early).
    EXPECT_GE(s.time, due - 1e-12) << j;
    EXPECT_LE(s.time, due + dt + 1e-12) << j;
    const long long k = std::llround(s.time / dt);
    EXPECT_EQ(s.reject_with_fate, k);
    EXPECT_EQ(s.reject_in_reject_container, k - k / 5);
    EXPECT_EQ(s.accept_with_fate, k / 2);
    EXPECT_EQ(s.accept_in_accept_container, k / 2);
    EXPECT_DOUBLE_EQ(s.tnr, static_cast<double>(k - k / 5) / static_cast<double>(k));
    EXPECT_EQ(s.tpr, 1.0);
    EXPECT_DOUBLE_EQ(s.tnr_width, WilsonInterval(k - k / 5, k).width());
    EXPECT_DOUBLE_EQ(s.tpr_width, WilsonInterval(k / 2, k / 2).width());
    if (j > 0) {
      EXPECT_LT(s.tnr_width, series.samples()[j - 1].tnr_width) << j;
      EXPECT_LT(s.tpr_width, series.samples()[j - 1].tpr_width) << j;
    }
  }
}

TEST(RateSeries, OneCallTakesAtMostOneSampleAndTheNextIsDueAtTheNextMultiple) {
  RateSeries series = MakeSeries(0.1);
  const FateTally empty;
  EXPECT_FALSE(series.Observe(0.0, empty));  // nothing at time 0
  EXPECT_FALSE(series.Observe(0.05, empty));
  EXPECT_TRUE(series.Observe(0.35, empty));  // three intervals passed: one sample
  EXPECT_FALSE(series.Observe(0.38, empty));
  EXPECT_TRUE(series.Observe(0.41, empty));
  ASSERT_EQ(series.samples().size(), 2u);
  EXPECT_EQ(series.samples()[0].time, 0.35);
  EXPECT_TRUE(std::isnan(series.samples()[0].tnr));  // no fates yet
  EXPECT_TRUE(std::isnan(series.samples()[0].tnr_width));
  series.SampleNow(0.42, empty);  // e.g. the end of the run
  EXPECT_EQ(series.samples().size(), 3u);
}

TEST(RateSeries, TargetReachedOnceEveryPresentClassIsCountedAndNarrow) {
  RateSeries series = MakeSeries(0.1);
  FateCounter c;
  EXPECT_FALSE(series.TargetReached(1.0));  // no sample yet
  for (int k = 1; k <= 10; ++k) RecordStep(&c, k);
  ASSERT_TRUE(series.Observe(0.1, c.tally()));
  // 10 reject fates, but only 5 accept fates (< 10): not yet, however wide the target.
  EXPECT_FALSE(series.TargetReached(1.0));
  for (int k = 11; k <= 20; ++k) RecordStep(&c, k);
  ASSERT_TRUE(series.Observe(0.2, c.tally()));
  const RateSample& s = series.samples().back();  // reject 16/20, accept 10/10
  const double widest = std::max(s.tnr_width, s.tpr_width);
  EXPECT_TRUE(series.TargetReached(widest));
  EXPECT_FALSE(series.TargetReached(widest - 1e-9));
  EXPECT_FALSE(series.TargetReached(0.01));
}

TEST(RateSeries, InvalidConfigurationsNameTheField) {
  RateSeries s;
  for (double bad : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const EngineError e = RateSeries::Build(RateSeriesConfig{bad, 10}, &s);
    EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
    EXPECT_NE(e.message.find("rate_series.interval:"), std::string::npos) << e.message;
  }
  const EngineError e = RateSeries::Build(RateSeriesConfig{0.1, 0}, &s);
  EXPECT_NE(e.message.find("rate_series.min_fates_for_target:"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine::sorting
