// The line_scan sorting model (PHYSICS.md §5): one detection line at x_d just before the
// belt edge measures y and the y-extent of a crossing particle; the particle is assumed to
// continue with v_x = v̄ (a configured mean particle velocity, e.g. from a transport study at
// the run's belt velocity) and v_y = 0:
//   t_A = t_d + (x_A - x_d) / v̄,   y_A = y.
#pragma once

#include "engine/core/engine_error.h"
#include "engine/sorting/detection/detection_types.h"

namespace sorter::engine::sorting {

struct LineScanPredictor {
  double x_detect = -0.005;               // m, <= 0: the line, 5 mm before the edge (our
                                          // choice of "just before": a 10 mm particle whose
                                          // centroid crosses it still lies on the belt)
  double x_activation = 0.03;             // m, > 0: x_A, from the adjustment table
  double mean_particle_velocity = 1.2;    // m/s, > 0: v̄

  // t_detect: s, when the particle's centroid crosses x_detect (the caller interpolates
  // between steps). The measurement's x is not used: at the line it is x_detect.
  ArrivalPrediction Predict(double t_detect, const Measurement& m) const;
};

// Names the first field out of range ("sorting.line_scan.<field>: ...").
EngineError ValidateLineScanPredictor(const LineScanPredictor& p);

}  // namespace sorter::engine::sorting
