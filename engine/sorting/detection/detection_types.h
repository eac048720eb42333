// What detection hands to the rest of the sorter (PHYSICS.md §5): a measurement of one
// particle in one camera frame (or at the scan line), and a prediction of when and where
// across the belt it reaches the activation position x_A.
//
// Frame (PHYSICS.md §1): x along the belt with the discharge edge at x = 0, y across the
// belt (0 .. 0.14 m). Particles are observed on the belt (x <= 0); x_A > 0 lies in free
// flight after the edge.
#pragma once

#include <cstdint>

namespace sorter::engine::sorting {

// One particle seen in one camera frame, or at the scan line.
struct Measurement {
  uint32_t truth_id = 0;   // the simulation's particle id: for evaluation and logs only;
                           // predictors never use it to associate measurements
  double x = 0.0;          // m, measured centroid (may carry noise)
  double y = 0.0;          // m, measured centroid (may carry noise)
  double y_extent = 0.0;   // m, measured width across the belt, >= 0
  bool reject = false;     // classified as reject material
};

// When and where across the belt a detected particle is predicted to reach x_A.
struct ArrivalPrediction {
  uint32_t particle = 0;       // line_scan / ICV: the measurement's truth id; tracking: the
                               // truth id held by most of the track's measurements (Track)
  uint64_t track_id = 0;       // tracking: >= 1; line_scan / ICV: 0
  bool reject = false;
  double detect_time = 0.0;    // s, when the prediction was made
  double arrival_time = 0.0;   // s, predicted t_A at x_A
  double y_at_arrival = 0.0;   // m, predicted y_A
  double y_extent = 0.0;       // m, predicted width across the belt
  double vx = 0.0, vy = 0.0;   // m/s, the velocity the prediction used
};

}  // namespace sorter::engine::sorting
