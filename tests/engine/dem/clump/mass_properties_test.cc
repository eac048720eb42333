// Mass properties against exact results. Tolerance: 3 x the standard error the code
// reports (its replicas are independent, unbiased estimates, so the true error should be
// below 3 sigma; these tests are what holds the reported error honest), plus 1e-12
// relative for rounding where the reported error can be exactly zero.
#include "engine/dem/clump/mass_properties.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <numbers>

#include "tests/engine/dem/clump/two_spheres.h"

namespace sorter::engine {
namespace {

constexpr double kDensity = 2541.0;
constexpr double kPi = std::numbers::pi;

MassPropertiesConfig Config(int cells) {
  MassPropertiesConfig c = DefaultMassPropertiesConfig();
  c.cells_per_axis = cells;
  c.replicas = 16;
  return c;
}

ClumpTemplate TwoSpheres(double r, double d, const Eigen::Vector3d& mid, const Eigen::Vector3d& u) {
  ClumpTemplate t;
  t.name = "pair";
  t.material = "brick";
  t.offsets = {mid - 0.5 * d * u, mid + 0.5 * d * u};
  t.radii = {r, r};
  return t;
}

void ExpectWithin(double value, double exact, double error, const char* what) {
  EXPECT_GT(error, 0.0) << what;
  EXPECT_LE(std::abs(value - exact), 3.0 * error + 1e-12 * std::abs(exact))
      << what << ": value " << value << " exact " << exact << " reported error " << error;
}

TEST(MassProperties, OneSphereMatchesTheClosedFormWithinTheReportedError) {
  const double r = 2e-3;
  ClumpTemplate t;
  t.name = "ball";
  t.material = "brick";
  t.offsets = {Eigen::Vector3d(1e-3, -2e-3, 0.5e-3)};
  t.radii = {r};
  const MassProperties p = ComputeMassProperties(t, kDensity, Config(48));
  const double v = 4.0 / 3.0 * kPi * r * r * r, m = kDensity * v, i = 0.4 * m * r * r;
  ExpectWithin(p.volume, v, p.volume_error, "volume");
  ExpectWithin(p.mass, m, p.mass_error, "mass");
  for (int k = 0; k < 3; ++k) {
    ExpectWithin(p.centre[k], t.offsets[0][k], p.centre_error[k], "centre");
    ExpectWithin(p.principal_moments[k], i, p.principal_moments_error[k], "principal moment");
    for (int l = 0; l < 3; ++l) {
      ExpectWithin(p.inertia(k, l), k == l ? i : 0.0, p.inertia_error(k, l), "inertia element");
    }
  }
  // The error is small at this modest resolution (not an estimate inflated to pass).
  EXPECT_LT(p.volume_error / v, 2e-4);
  EXPECT_NEAR(p.principal_axes.determinant(), 1.0, 1e-12);
}

TEST(MassProperties, TwoOverlappingSpheresMatchTheExactUnion) {
  const double r = 1.5e-3, d = 1.8e-3;
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, -1).normalized();
  const Eigen::Vector3d mid(0.3e-3, -0.2e-3, 0.1e-3);
  const ClumpTemplate t = TwoSpheres(r, d, mid, u);
  const MassProperties p = ComputeMassProperties(t, kDensity, Config(64));

  const testing::TwoSphereExact exact = testing::ExactTwoSpheres(r, d, kDensity);
  // The test's own quadrature agrees with the lens formula (checks the reference).
  const double lens = kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  const double v_exact = 2 * 4.0 / 3.0 * kPi * r * r * r - lens;
  ASSERT_NEAR(exact.volume / v_exact, 1.0, 1e-12);

  ExpectWithin(p.volume, v_exact, p.volume_error, "volume");
  for (int k = 0; k < 3; ++k) ExpectWithin(p.centre[k], mid[k], p.centre_error[k], "centre");
  // Elongated along u: the smallest moment is about the line of centres.
  ExpectWithin(p.principal_moments[0], exact.axial, p.principal_moments_error[0], "axial");
  ExpectWithin(p.principal_moments[1], exact.transverse, p.principal_moments_error[1], "transverse");
  ExpectWithin(p.principal_moments[2], exact.transverse, p.principal_moments_error[2], "transverse");
  // Axis: first-order perturbation turns it by (off-diagonal error) / (moment gap).
  const double angle_tol =
      3.0 * p.inertia_error.maxCoeff() / (exact.transverse - exact.axial) + 1e-9;
  EXPECT_GE(std::abs(p.principal_axes.col(0).dot(u)), std::cos(angle_tol));
  EXPECT_NEAR(p.principal_axes.determinant(), 1.0, 1e-12);
}

TEST(MassProperties, PrincipalFrameHasTheCentreAtTheOriginAndDiagonalInertia) {
  const ClumpTemplate t =
      TwoSpheres(1.5e-3, 1.8e-3, Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(0, 0.6, 0.8));
  const MassProperties p = ComputeMassProperties(t, kDensity, Config(48));
  const MassProperties q = ComputeMassProperties(ToPrincipalFrame(t, p), kDensity, Config(48));
  for (int k = 0; k < 3; ++k) {
    // Both estimates carry errors: combine them.
    EXPECT_LE(std::abs(q.centre[k]), 3.0 * std::hypot(p.centre_error[k], q.centre_error[k]) + 1e-15);
    for (int l = 0; l < 3; ++l) {
      if (k != l) {
        EXPECT_LE(std::abs(q.inertia(k, l)),
                  3.0 * std::hypot(p.inertia_error.maxCoeff(), q.inertia_error(k, l)));
      }
    }
  }
}

TEST(MassProperties, TouchingSpheresAreTwoWholeSpheres) {
  const double r = 1.2e-3, d = 2.0 * r;
  const ClumpTemplate t = TwoSpheres(r, d, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  const MassProperties p = ComputeMassProperties(t, kDensity, Config(64));
  const double v1 = 4.0 / 3.0 * kPi * r * r * r, m1 = kDensity * v1;
  ExpectWithin(p.volume, 2 * v1, p.volume_error, "volume");
  ExpectWithin(p.principal_moments[0], 2 * 0.4 * m1 * r * r, p.principal_moments_error[0], "axial");
  const double trans = 2 * (0.4 * m1 * r * r + m1 * r * r);  // parallel axes at distance r
  ExpectWithin(p.principal_moments[1], trans, p.principal_moments_error[1], "transverse");
  ExpectWithin(p.principal_moments[2], trans, p.principal_moments_error[2], "transverse");
}

TEST(MassProperties, ErrorFallsAsTheResolutionGrows) {
  const double r = 1.5e-3, d = 1.8e-3;
  const ClumpTemplate t = TwoSpheres(r, d, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const testing::TwoSphereExact exact = testing::ExactTwoSpheres(r, d, kDensity);
  double previous_error = 1e300, coarsest_error = 0.0;
  for (int cells : {12, 24, 48, 96}) {
    const MassProperties p = ComputeMassProperties(t, kDensity, Config(cells));
    ExpectWithin(p.volume, exact.volume, p.volume_error, "volume");
    ExpectWithin(p.principal_moments[0], exact.axial, p.principal_moments_error[0], "axial");
    // Lattice-counting errors fall like h^1.5 or faster: at least a factor 2 per halving.
    EXPECT_LT(p.volume_error, 0.5 * previous_error) << cells;
    previous_error = p.volume_error;
    if (cells == 12) coarsest_error = p.volume_error;
    if (cells == 96) {
      EXPECT_LT(std::abs(p.volume - exact.volume), coarsest_error);
      EXPECT_LT(p.volume_error, coarsest_error / 8.0);
    }
  }
}

}  // namespace
}  // namespace sorter::engine
