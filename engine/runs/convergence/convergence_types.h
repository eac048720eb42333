// What a convergence run answers (issue 5): one scene run at a ladder of steps, each run
// compared with a reference, giving the error of named quantities against the step and
// the wall time (a work-precision table), and the observed order of convergence.
#pragma once

#include <string>
#include <vector>

namespace sorter::engine::convergence {

// One run of the ladder and one quantity it measured.
struct ConvergenceRow {
  std::string subject;           // flight_2d, ejection, collision, sorting
  std::string quantity;          // e.g. end_point, x_end, cor, tnr
  std::string unit;              // of value, reference and error ("m", "1", "m/s")
  std::string integrator;        // e.g. rk4, velocity_verlet_drag_relaxation
  double time_step = 0.0;        // s (first trial step for an adaptive integrator)
  double tolerance = 0.0;        // relative, adaptive integrators only
  double value = 0.0;            // the run's value (NaN when the quantity has none, e.g. the 2D end point distance)
  double reference = 0.0;        // what it is compared with
  double error = 0.0;            // |value - reference| (for vectors: the distance)
  double wall_time_seconds = 0.0;
  long long steps = 0;           // integrator (DEM) steps of the run
  // log(e_i / e_{i+1}) / log(h_i / h_{i+1}) against the previous, coarser row of this
  // quantity and integrator; NaN for the first row or when an error is zero.
  double observed_order = 0.0;
  // Statistical 95 % interval of the value where it has one (the sorting rates, Wilson);
  // NaN otherwise. Beside the error it shows whether discretisation or counting dominates.
  double interval_lo = 0.0, interval_hi = 0.0;
};

// The order of one quantity and integrator over the whole ladder.
struct ConvergenceOrderRow {
  std::string subject, quantity, integrator;
  // Least squares slope of log error against log step over the rows whose error stands
  // above the floor (round-off, reference uncertainty); NaN with fewer than two such rows.
  double fitted_order = 0.0;
  double formal_order = 0.0;     // the integrator's order for a smooth solution
  int rows_fitted = 0;
  double error_floor = 0.0;      // rows at or below it are not fitted
  bool smooth = true;            // the solution is smooth; when false, the formal order need not show
  std::string note;              // why it is not smooth, or what the reference is
};

struct ConvergenceResult {
  std::string subject;
  std::string reference;         // how the reference was obtained, for the reader
  double reference_uncertainty = 0.0;  // in the quantity's unit where known, else 0
  std::vector<ConvergenceRow> rows;
  std::vector<ConvergenceOrderRow> orders;
  double wall_time_seconds = 0.0;
};

}  // namespace sorter::engine::convergence
