#include "engine/sorting/detection/line_scan_predictor.h"

namespace sorter::engine::sorting {

ArrivalPrediction LineScanPredictor::Predict(double t_detect, const Measurement& m) const {
  ArrivalPrediction p;
  p.particle = m.truth_id;
  p.reject = m.reject;
  p.detect_time = t_detect;
  p.arrival_time = t_detect + (x_activation - x_detect) / mean_particle_velocity;
  p.y_at_arrival = m.y;
  p.y_extent = m.y_extent;
  p.vx = mean_particle_velocity;
  p.vy = 0.0;
  return p;
}

EngineError ValidateLineScanPredictor(const LineScanPredictor& p) {
  if (!(p.x_detect <= 0.0)) return EngineError::Invalid("sorting.line_scan.x_detect: must be <= 0 (on the belt)");
  if (!(p.x_activation > 0.0)) {
    return EngineError::Invalid("sorting.line_scan.x_activation: must be > 0 (after the belt edge)");
  }
  if (!(p.mean_particle_velocity > 0.0)) {
    return EngineError::Invalid("sorting.line_scan.mean_particle_velocity: must be > 0");
  }
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
