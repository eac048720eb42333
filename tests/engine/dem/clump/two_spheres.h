// Exact reference values for the union of two equal spheres, computed in the tests
// independently of the code under test.
//
// Along the line of centres (x, origin at the midpoint, centres at -+ d/2) every slice of
// the union is one disc, of the larger of the two spheres' slice radii; for x >= 0 that is
// the sphere at +d/2, so rho^2(x) = r^2 - (x - d/2)^2 on [0, d/2 + r] (and mirrored). The
// moments are then 1-D integrals of polynomials:
//
//   V        = 2 int pi rho^2 dx
//   I_axial  = 2 rho_m int (pi/2) rho^4 dx                  (discs about their axis)
//   I_trans  = 2 rho_m int (pi rho^2 x^2 + (pi/4) rho^4) dx  (discs about a diameter,
//                                                             shifted by x)
//
// integrated by composite Simpson (exact for these degree-4 polynomials up to rounding).
#pragma once

#include <numbers>

namespace sorter::engine::testing {

struct TwoSphereExact {
  double volume, axial, transverse;  // m^3, kg m^2, kg m^2
};

inline TwoSphereExact ExactTwoSpheres(double r, double d, double density) {
  const int n = 2000;  // Simpson intervals, even
  const double a = 0.0, b = d / 2 + r, h = (b - a) / n;
  double v = 0, ax = 0, tr = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = a + i * h;
    const double rho2 = r * r - (x - d / 2) * (x - d / 2);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    v += w * std::numbers::pi * rho2;
    ax += w * std::numbers::pi / 2 * rho2 * rho2;
    tr += w * (std::numbers::pi * rho2 * x * x + std::numbers::pi / 4 * rho2 * rho2);
  }
  const double f = 2.0 * h / 3.0;
  return {f * v, density * f * ax, density * f * tr};
}

}  // namespace sorter::engine::testing
