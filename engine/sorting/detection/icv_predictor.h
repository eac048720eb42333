// The ideal_constant_velocity (ICV) sorting model (PHYSICS.md §5): a numerical benchmark,
// not a real camera. At the crossing of the line x_d the particle's exact velocity
// (v_x, v_y) is known, and the particle is assumed to keep it:
//   t_A = t_d + (x_A - x_d) / v_x,   y_A = y + v_y (t_A - t_d).
// A particle with v_x <= 0 never reaches x_A: no prediction.
#pragma once

#include <optional>

#include "engine/core/engine_error.h"
#include "engine/sorting/detection/detection_types.h"

namespace sorter::engine::sorting {

struct IcvPredictor {
  double x_detect = -0.005;     // m, <= 0: the line (same default as LineScanPredictor)
  double x_activation = 0.03;   // m, > 0: x_A, from the adjustment table

  // t_detect: s, when the centroid crosses x_detect; (vx, vy): m/s, its exact velocity then.
  std::optional<ArrivalPrediction> Predict(double t_detect, const Measurement& m, double vx, double vy) const;
};

// Names the first field out of range ("sorting.icv.<field>: ...").
EngineError ValidateIcvPredictor(const IcvPredictor& p);

}  // namespace sorter::engine::sorting
