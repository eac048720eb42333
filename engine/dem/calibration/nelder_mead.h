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
// (relative to the ranges) are both below their tolerances. Optionally a coarse grid
// picks the start (NelderMeadOptions::start_grid).
#pragma once

#include <functional>
#include <vector>

namespace sorter::engine::dem {

struct NelderMeadOptions {
  int max_evaluations = 40;        // objective calls, >= n + 1
  double initial_step = 0.25;      // of each range, in (0, 1]
  double value_tolerance = 1e-6;   // spread of the simplex's values
  double extent_tolerance = 1e-3;  // simplex size as a fraction of the ranges
  // Points per parameter of a coarse grid over the box, evaluated before the simplex; the
  // best of the grid and x0 starts it, with its steps cut to half a grid spacing. A
  // DEM response can be flat or noisy in parts of a range (a pile's angle saturates at
  // high friction), and a simplex started in such a part walks off along the noise; the
  // grid finds the part where the response carries information. 0 = start at x0. The
  // grid has start_grid^n points, all counted against max_evaluations.
  int start_grid = 0;
};

struct NelderMeadResult {
  std::vector<double> x;  // best point found
  double value = 0.0;
  int evaluations = 0;      // objective values used, repeated ones included
  int repeated = 0;         // of those, points seen before (answered without calling f)
  bool converged = false;  // stopped by the tolerances rather than the budget
};

// Minimises f over the box [lo, hi] from x0 (clamped into the box).
// REQUIRES: lo, hi, x0 of one size n >= 1 and lo[i] < hi[i].
NelderMeadResult MinimiseNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    std::vector<double> x0, const std::vector<double>& lo,
                                    const std::vector<double>& hi, const NelderMeadOptions& options);

}  // namespace sorter::engine::dem
