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

TEST(NelderMead, KeepsToTheEvaluationBudget) {
  int calls = 0;
  auto f = [&](const std::vector<double>& x) {
    ++calls;
    return std::pow(1.0 - x[0], 2) + 100.0 * std::pow(x[1] - x[0] * x[0], 2);  // Rosenbrock
  };
  NelderMeadOptions o;
  o.max_evaluations = 25;
  const NelderMeadResult r = MinimiseNelderMead(f, {-1.0, 1.0}, {-2.0, -2.0}, {2.0, 2.0}, o);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LE(calls, 25 + 1);  // the budget is checked before each step; a step may add one call
  EXPECT_LT(r.value, f({-1.0, 1.0}));
}

}  // namespace
}  // namespace sorter::engine::dem
