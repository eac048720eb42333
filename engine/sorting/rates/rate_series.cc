#include "engine/sorting/rates/rate_series.h"

#include <cmath>

namespace sorter::engine::sorting {

EngineError RateSeries::Build(const RateSeriesConfig& config, RateSeries* out) {
  if (!(config.interval > 0.0) || !std::isfinite(config.interval))
    return EngineError::Invalid("rate_series.interval: must be finite and > 0");
  if (config.min_fates_for_target < 1) return EngineError::Invalid("rate_series.min_fates_for_target: must be >= 1");
  RateSeries series;
  series.config_ = config;
  series.next_sample_ = config.interval;
  *out = std::move(series);
  return EngineError::Ok();
}

bool RateSeries::Observe(double time, const FateTally& tally) {
  if (time < next_sample_) return false;
  SampleNow(time, tally);
  // The next multiple of the interval after `time`; the check guards against the
  // quotient rounding down at an exact multiple.
  next_sample_ = (std::floor(time / config_.interval) + 1.0) * config_.interval;
  if (next_sample_ <= time) next_sample_ += config_.interval;
  return true;
}

void RateSeries::SampleNow(double time, const FateTally& tally) {
  last_ = ComputeSortingRates(tally);
  RateSample s;
  s.time = time;
  s.reject_with_fate = last_.reject.with_fate;
  s.reject_in_reject_container = last_.reject.right_container.count;
  s.accept_with_fate = last_.accept.with_fate;
  s.accept_in_accept_container = last_.accept.right_container.count;
  s.in_flight = last_.reject.in_flight + last_.accept.in_flight;
  s.tnr = last_.tnr();
  s.tnr_width = last_.reject.right_container.ci95.width();
  s.tpr = last_.tpr();
  s.tpr_width = last_.accept.right_container.ci95.width();
  samples_.push_back(s);
}

bool RateSeries::TargetReached(double target_width) const {
  if (samples_.empty()) return false;
  return RatesWithinTarget(last_, target_width, config_.min_fates_for_target);
}

}  // namespace sorter::engine::sorting
