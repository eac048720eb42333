// Drag shape data against exact results. Tolerance: 3 x the reported standard error
// (independent unbiased replicas, as in mass_properties_test.cc), plus 1e-12 relative for
// rounding; single-replica rasters use the bound (perimeter x pixel size) on the area of
// the pixels the outline crosses. A table of 162 independent estimates is tested as a
// statistic: an honest 1-sigma error puts about 0.3-1 % of them beyond 3 sigma (normal vs
// Student t with 15 degrees of freedom), so we allow 2 % beyond 3 sigma and none beyond
// 5 sigma.
#include "engine/dem/clump/shape_data.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "engine/dem/clump/mass_properties.h"

namespace sorter::engine {
namespace {

constexpr double kPi = std::numbers::pi;

ShapeDataConfig Modest() {
  ShapeDataConfig c = DefaultShapeDataConfig();
  c.projection_pixels = 64;
  c.projection_replicas = 16;
  c.surface_points_per_sphere = 1000;
  c.surface_replicas = 8;
  return c;
}

ClumpTemplate Pair(double r, double d) {
  ClumpTemplate t;
  t.name = "pair";
  t.material = "brick";
  t.offsets = {Eigen::Vector3d(0, 0, -d / 2), Eigen::Vector3d(0, 0, d / 2)};
  t.radii = {r, r};
  return t;
}

TEST(ShapeData, OneSphereHasUnitSphericitiesAndADiscShadowEverywhere) {
  const double r = 1.8e-3;
  ClumpTemplate t;
  t.name = "ball";
  t.material = "brick";
  t.offsets = {Eigen::Vector3d(0.4e-3, 0.1e-3, -0.3e-3)};
  t.radii = {r};
  MassPropertiesConfig mc = DefaultMassPropertiesConfig();
  mc.cells_per_axis = 48;
  const MassProperties p = ComputeMassProperties(t, 2565.0, mc);
  const ShapeData s = ShapeData::Compute(t, p.volume, p.volume_error, Modest());

  const double disc = kPi * r * r;
  double worst_area_error = 0.0;
  int beyond3 = 0;
  for (int i = 0; i < s.directions().size(); ++i) {
    const double e = s.projection_table().area_error[i];
    EXPECT_GT(e, 0.0);
    const double z = std::abs(s.projection_table().area[i] - disc) / e;
    EXPECT_LE(z, 5.0) << "direction " << i;
    beyond3 += z > 3.0 ? 1 : 0;
    worst_area_error = std::max(worst_area_error, e);
  }
  EXPECT_LE(beyond3, s.directions().size() / 50) << beyond3 << " of " << s.directions().size();
  // Interpolated values are convex combinations of table values.
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.4, 0.8)}) {
    EXPECT_LE(std::abs(s.ProjectionArea(d) - disc), 3.0 * worst_area_error);
  }
  // The whole surface is exposed: the estimate is exact (error 0) up to rounding.
  EXPECT_NEAR(s.surface_area(), 4.0 * kPi * r * r, 1e-12 * r * r);
  EXPECT_LE(std::abs(s.sphericity() - 1.0), 3.0 * s.sphericity_error() + 1e-12);
  EXPECT_LE(std::abs(s.equivalent_diameter() - 2 * r),
            3.0 * (2 * r) * p.volume_error / p.volume / 3.0 + 1e-15);
  // phi_perp = (pi d_eq^2 / 4) / A: relative errors of V^(2/3) and A in quadrature.
  const double rel = std::hypot(2.0 / 3.0 * p.volume_error / p.volume, worst_area_error / disc);
  EXPECT_LE(std::abs(s.CrosswiseSphericity(Eigen::Vector3d(0, 1, 1)) - 1.0), 3.0 * rel);
  // Every caliper width of a sphere is its diameter.
  EXPECT_NEAR(s.smallest_dimension(), 2 * r, 1e-15);
  EXPECT_LT(s.max_relative_projection_error(), 5e-3);
}

TEST(ShapeData, TwoOverlappingSpheresHaveTheExactSurfaceAndShadows) {
  const double r = 1.5e-3, d = 1.8e-3;
  const ClumpTemplate t = Pair(r, d);
  double area = 0, error = 0;
  ComputeSurfaceArea(t, 2000, 8, 7, &area, &error);
  // Each sphere loses a cap of height r - d/2, area 2 pi r (r - d/2).
  const double exact = 2.0 * (4 * kPi * r * r - 2 * kPi * r * (r - d / 2));
  EXPECT_GT(error, 0.0);
  EXPECT_LE(std::abs(area - exact), 3.0 * error);
  EXPECT_LT(error / exact, 2e-3);

  // Along the line of centres the discs coincide; across it, two discs minus their lens.
  const int pixels = 512;
  const double along = ProjectionArea(t, Eigen::Vector3d::UnitZ(), pixels);
  EXPECT_NEAR(along, kPi * r * r, 2 * kPi * r * (2 * r / pixels));
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - d / 2 * std::sqrt(4 * r * r - d * d);
  const double across = ProjectionArea(t, Eigen::Vector3d(1, 1, 0), pixels);
  const double perimeter = 2 * 2 * kPi * r;  // bound: both full circles
  EXPECT_NEAR(across, 2 * kPi * r * r - lens, perimeter * (2 * r + d) / pixels);
  // Smallest dimension: across the line of centres, 2r.
  EXPECT_NEAR(SmallestDimension(t), 2 * r, 1e-12);
}

TEST(ShapeData, TouchingSpheresKeepTheirWholeSurface) {
  const double r = 1.2e-3;
  double area = 0, error = 0;
  ComputeSurfaceArea(Pair(r, 2 * r), 1000, 4, 3, &area, &error);
  EXPECT_NEAR(area, 2 * 4 * kPi * r * r, 1e-12 * r * r);
}

TEST(SmallestDimension, IsTheThicknessOfAFlatRowAndFoundOffTheTableDirections) {
  // Three spheres in a tilted plane: the thinnest width is 2r along the plane normal,
  // which is no table direction, so this exercises the refinement.
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 0.93).normalized();
  const Eigen::Vector3d a = n.cross(Eigen::Vector3d::UnitX()).normalized(), b = n.cross(a);
  ClumpTemplate t;
  t.name = "row";
  t.material = "brick";
  t.offsets = {Eigen::Vector3d::Zero(), 2e-3 * a, 1.3e-3 * b};
  t.radii = {1e-3, 1e-3, 1e-3};
  EXPECT_NEAR(SmallestDimension(t), 2e-3, 1e-10);
}

}  // namespace
}  // namespace sorter::engine
