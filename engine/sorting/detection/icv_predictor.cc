#include "engine/sorting/detection/icv_predictor.h"

namespace sorter::engine::sorting {

std::optional<ArrivalPrediction> IcvPredictor::Predict(double t_detect, const Measurement& m, double vx,
                                                       double vy) const {
  if (!(vx > 0.0)) return std::nullopt;
  const double flight = (x_activation - x_detect) / vx;
  ArrivalPrediction p;
  p.particle = m.truth_id;
  p.reject = m.reject;
  p.detect_time = t_detect;
  p.arrival_time = t_detect + flight;
  p.y_at_arrival = m.y + vy * flight;
  p.y_extent = m.y_extent;
  p.vx = vx;
  p.vy = vy;
  return p;
}

EngineError ValidateIcvPredictor(const IcvPredictor& p) {
  if (!(p.x_detect <= 0.0)) return EngineError::Invalid("sorting.icv.x_detect: must be <= 0 (on the belt)");
  if (!(p.x_activation > 0.0)) return EngineError::Invalid("sorting.icv.x_activation: must be > 0 (after the belt edge)");
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
