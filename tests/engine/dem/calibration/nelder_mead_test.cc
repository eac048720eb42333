// Nelder-Mead on functions whose minimum is known.
#include "engine/dem/calibration/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::dem {
namespace {

TEST(NelderMead, FindsTheMinimumOfAQuadraticInsideTheBox) {
  auto f = [](const std::vector<double>& x) {
    return (x[0] - 0.3) * (x[0] - 0.3) + 10.0 * (x[1] - 0.02) * (x[1] - 0.02);
  };
  NelderMeadOptions o;
  o.max_evaluations = 400;
  o.value_tolerance = 1e-14;
  o.extent_tolerance = 1e-7;
  const NelderMeadResult r = MinimiseNelderMead(f, {0.5, 0.01}, {0.0, 0.0}, {1.0, 0.1}, o);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 0.3, 1e-5);  // extent tolerance 1e-7 of the ranges, with margin
  EXPECT_NEAR(r.x[1], 0.02, 1e-5);
  EXPECT_LE(r.evaluations, 400);
}

TEST(NelderMead, StopsOnTheBoundWhenTheMinimumIsOutside) {
  auto f = [](const std::vector<double>& x) { return (x[0] - 2.0) * (x[0] - 2.0); };
  NelderMeadOptions o;
  o.max_evaluations = 100;
  const NelderMeadResult r = MinimiseNelderMead(f, {0.5}, {0.0}, {1.0}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.value, 1.0, 2e-3);
}

// A simplex pressed against a face revisits the clamped face point; each objective value is
// a DEM run, so a revisit must not run it again.
TEST(NelderMead, AnswersARevisitedPointWithoutCallingTheObjective) {
  int calls = 0;
  std::vector<std::vector<double>> points;
  auto f = [&](const std::vector<double>& x) {
    ++calls;
    for (const auto& p : points) EXPECT_NE(p, x) << "point " << x[0] << " evaluated twice";
    points.push_back(x);
    return (x[0] - 2.0) * (x[0] - 2.0);
  };
  NelderMeadOptions o;
  o.max_evaluations = 30;
  const NelderMeadResult r = MinimiseNelderMead(f, {0.5}, {0.0}, {1.0}, o);
  EXPECT_GT(r.repeated, 0);
  EXPECT_EQ(calls, r.evaluations - r.repeated);
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
}

TEST(NelderMead, KeepsToTheEvaluationBudget) {
  int calls = 0;
  auto f = [&](const std::vector<double>& x) {
    ++calls;
    return std::pow(1.0 - x[0], 2) + 100.0 * std::pow(x[1] - x[0] * x[0], 2);  // Rosenbrock
  };
  NelderMeadOptions o;
  o.max_evaluations = 25;
  const NelderMeadResult r = MinimiseNelderMead(f, {-1.0, 1.0}, {-2.0, -2.0}, {2.0, 2.0}, o);
  EXPECT_EQ(r.evaluations - r.repeated, calls);
  EXPECT_LE(calls, 25 + 1);  // the budget is checked before each step; a step may add one call
  EXPECT_LT(r.value, f({-1.0, 1.0}));
}

// A response that misleads a simplex started at x0 = 0.5 (it falls toward the upper bound,
// a local minimum) but has its global minimum at 0.2: the start grid finds the right basin.
TEST(NelderMead, StartGridFindsTheBasinASimplexFromX0Misses) {
  auto f = [](const std::vector<double>& x) {
    const double a = x[0] - 0.2, b = x[0] - 1.0;
    return std::min(a * a * 40.0, 0.3 + b * b);  // global 0 at 0.2, local 0.3 at 1.0
  };
  NelderMeadOptions plain;
  plain.max_evaluations = 40;
  const NelderMeadResult from_x0 = MinimiseNelderMead(f, {0.5}, {0.0}, {1.0}, plain);
  EXPECT_GT(from_x0.x[0], 0.6);  // the trap this option exists for
  NelderMeadOptions grid = plain;
  grid.start_grid = 5;  // 0, 0.25, 0.5, 0.75, 1
  const NelderMeadResult r = MinimiseNelderMead(f, {0.5}, {0.0}, {1.0}, grid);
  EXPECT_NEAR(r.x[0], 0.2, 1e-2);
  EXPECT_LE(r.evaluations, 40);
}

}  // namespace
}  // namespace sorter::engine::dem
