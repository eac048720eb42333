// A small derivative-free minimiser for the calibration stages: Nelder-Mead on a box.
//
// Why this one: each objective value is a DEM run (seconds to minutes) with run-to-run
// noise, the stages have one to three parameters, and there is no gradient. Nelder-Mead
// needs n + 1 values to start and usually one or two per iteration. Bounds are kept by
// clamping every trial point into the box (the simplex may then flatten against a face,
// which is what a fit that wants to leave its range should do). The initial simplex
// steps a fraction of each range from the start point, toward the far side of the range.
// Coefficients are the standard ones (reflection 1, expansion 2, contraction 1/2,
// shrink 1/2). It stops at max_evaluations or when the simplex's values and extent
// (relative to the ranges) are both below their tolerances.
#pragma once

#include <functional>
#include <vector>

namespace sorter::engine::dem {

struct NelderMeadOptions {
  int max_evaluations = 40;        // objective calls, >= n + 1
  double initial_step = 0.25;      // of each range, in (0, 1]
  double value_tolerance = 1e-6;   // spread of the simplex's values
  double extent_tolerance = 1e-3;  // simplex size as a fraction of the ranges
};

struct NelderMeadResult {
  std::vector<double> x;  // best point found
  double value = 0.0;
  int evaluations = 0;
  bool converged = false;  // stopped by the tolerances rather than the budget
};

// Minimises f over the box [lo, hi] from x0 (clamped into the box).
// REQUIRES: lo, hi, x0 of one size n >= 1 and lo[i] < hi[i].
NelderMeadResult MinimiseNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    std::vector<double> x0, const std::vector<double>& lo,
                                    const std::vector<double>& hi, const NelderMeadOptions& options);

}  // namespace sorter::engine::dem
