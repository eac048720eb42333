// Running estimates of a sorting run (seed Figs. 13-19 report the rates' convergence):
// every `interval` of simulated time a sample of the counts so far, the TNR and TPR and the
// widths of their Wilson 95 % intervals, so that the statistical error of each rate can be
// plotted against run time and a run can stop once it is small enough.
//
// Observe is called with the run's time (every step, or whenever convenient). A sample is
// taken at the first call with time >= the next multiple of interval, and carries that
// call's time and the counts as they are then (so, called every step, within one step of
// the grid); one call takes at most one sample, and the next is due at the next multiple
// after it. No sample is taken at time 0, when nothing can have a fate yet.
//
// The stop (our choice of the minimum): TargetReached when, in the last sample, every class
// with at least one fate has at least min_fates_for_target (default 10) fates and an
// interval no wider than the target, so that a lucky 5/5 (width 0.43) never stops a run
// that asked for 0.5, and at least one class has a fate.
#pragma once

#include <vector>

#include "engine/core/engine_error.h"
#include "engine/sorting/rates/fate_counter.h"
#include "engine/sorting/rates/sorting_rates.h"

namespace sorter::engine::sorting {

struct RateSeriesConfig {
  double interval = 0.1;               // s, > 0 and finite; default 0.1
  long long min_fates_for_target = 10; // >= 1; default 10
};

struct RateSample {
  double time = 0.0;  // s
  long long reject_with_fate = 0, reject_in_reject_container = 0;
  long long accept_with_fate = 0, accept_in_accept_container = 0;
  long long in_flight = 0;  // both classes, as recorded so far (usually 0 until the end)
  double tnr = 0.0, tnr_width = 0.0;  // NaN while no reject particle has a fate
  double tpr = 0.0, tpr_width = 0.0;  // NaN while no accept particle has a fate
};

class RateSeries {
 public:
  RateSeries() = default;  // use Build

  // InvalidConfig naming the field ("rate_series.interval", "rate_series.min_fates_for_target").
  static EngineError Build(const RateSeriesConfig& config, RateSeries* out);

  // Takes a sample when due (see above); returns whether it did. REQUIRES: time finite and
  // non-decreasing over the calls.
  bool Observe(double time, const FateTally& tally);
  // Takes a sample now whatever the grid (e.g. at the end of the run).
  void SampleNow(double time, const FateTally& tally);

  bool TargetReached(double target_width) const;

  const std::vector<RateSample>& samples() const { return samples_; }
  const RateSeriesConfig& config() const { return config_; }

 private:
  RateSeriesConfig config_;
  double next_sample_ = 0.0;  // s
  std::vector<RateSample> samples_;
  SortingRates last_;
};

}  // namespace sorter::engine::sorting
