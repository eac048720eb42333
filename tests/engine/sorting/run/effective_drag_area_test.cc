// The drag area the 2D adjustment model flies a template with (EffectiveDragAreas,
// engine/sorting/run/sorting_setup.h) against hand values, and against the 3D drag law the
// jets apply in the run (JetDragForcing: fluid::ComputeDragRate with the template's
// A_perp(d) and phi_perp(d) lookups), for a sphere and a dumbbell of two touching spheres.
//
// Hand values (PHYSICS.md §4, Hoelzer & Sommerfeld with base-10 logs):
//  - sphere of radius r: d_eq = 2r, phi = phi_perp = 1, A_perp = pi r^2 in every direction,
//    c_D = 24/Re + 3/sqrt(Re) + 0.42; at Re = 5000: 0.467226.
//  - dumbbell, two spheres of radius r touching at the origin on the x axis: V = 8/3 pi r^3
//    (no overlap), d_eq = 2^(4/3) r, surface 8 pi r^2 (none buried), so
//    phi = pi d_eq^2 / (8 pi r^2) = 2^(2/3) / 2 = 0.793701. Seen at angle theta to its axis
//    the two discs' centres are s = 2 r sin(theta) apart:
//      A_perp = 2 pi r^2 - lens(s), lens(s) = 2 r^2 acos(s / 2r) - (s/2) sqrt(4 r^2 - s^2)
//    (pi r^2 end-on, 2 pi r^2 broadside), and phi_perp = (pi d_eq^2 / 4) / A_perp
//    (2^(2/3) = 1.587 end-on, 0.793701 broadside). Broadside at Re = 5000:
//    c_D = 8/(Re sqrt 0.7937) + 16/(Re sqrt 0.7937) + 3/(sqrt(Re) 0.7937^0.75)
//          + 0.42 10^(0.4 (-log10 0.7937)^0.2) / 0.7937 = 1.002403.
// The lookup's Re is rho_f d_eq u / eta_f with u the analytic jet's slice speed on its axis
// at the target outlet distance (3 cm), the particle at rest.
//
// Tolerance: the sphere areas come from a 128-pixel raster with random shifts (about
// 0.1 % per direction); hand against code is checked to 0.5 %, code against code (2D
// lookup against the 3D law with the same table) to 1e-12 relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/dem/clump/shape_data.h"
#include "engine/fluid/drag_law.h"
#include "engine/fluid/twin_jet.h"
#include "engine/sorting/run/sorting_config.h"
#include "engine/sorting/run/sorting_setup.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kR = 2e-3;  // m, sphere radius (a 4 mm particle, the seed's sieve range)
constexpr double kPi = std::numbers::pi;

ShapeData SphereShape() {
  ClumpTemplate t;
  t.name = "sphere";
  t.material = "test";
  t.offsets = {Eigen::Vector3d::Zero()};
  t.radii = {kR};
  return ShapeData::Compute(t, 4.0 / 3.0 * kPi * kR * kR * kR, 0.0, DefaultShapeDataConfig());
}

ShapeData DumbbellShape() {
  ClumpTemplate t;
  t.name = "dumbbell";
  t.material = "test";
  t.offsets = {Eigen::Vector3d(-kR, 0.0, 0.0), Eigen::Vector3d(kR, 0.0, 0.0)};
  t.radii = {kR, kR};
  return ShapeData::Compute(t, 8.0 / 3.0 * kPi * kR * kR * kR, 0.0, DefaultShapeDataConfig());
}

double HandHolzerSommerfeld(double re, double phi, double phi_perp) {
  return 8.0 / (re * std::sqrt(phi_perp)) + 16.0 / (re * std::sqrt(phi)) + 3.0 / (std::sqrt(re) * std::pow(phi, 0.75)) +
         0.42 * std::pow(10.0, 0.4 * std::pow(-std::log10(phi), 0.2)) / phi_perp;
}

double DumbbellArea(const Eigen::Vector3d& d) {
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - d.normalized().x() * d.normalized().x()));
  const double s = 2.0 * kR * sin_theta;
  const double lens = 2.0 * kR * kR * std::acos(s / (2.0 * kR)) - 0.5 * s * std::sqrt(4.0 * kR * kR - s * s);
  return 2.0 * kPi * kR * kR - lens;
}

double LookupReynolds(const SortingRunConfig& c, double d_eq) {
  const double u = TwinJet(c.jet).SliceSpeed(c.adjustment.target_outlet_distance, 0.0);
  return c.air_density * d_eq * u / c.air_viscosity;
}

// min/max over the table of c_D A as the run's JetDragForcing computes it for a particle
// at rest in air of speed u along each table direction.
void ThreeDExtremes(const SortingRunConfig& c, const ShapeData& d, double* lo, double* hi) {
  const double u = TwinJet(c.jet).SliceSpeed(c.adjustment.target_outlet_distance, 0.0);
  const fluid::AirProperties air{c.air_density, c.air_viscosity};
  const fluid::DragShape body{1e-4, d.equivalent_diameter(), d.sphericity()};
  const fluid::DragAreaReference ref = c.drag_area == DragAreaKind::kProjection
                                           ? fluid::DragAreaReference::kProjection
                                           : fluid::DragAreaReference::kEquivalentSphere;
  *lo = std::numeric_limits<double>::infinity();
  *hi = 0.0;
  for (const Eigen::Vector3d& dir : d.directions().directions()) {
    const fluid::DragRate r =
        fluid::ComputeDragRate(body, d.ProjectionArea(dir), d.CrosswiseSphericity(dir), u * dir, air, 1.0, ref);
    const double cd_area = 2.0 * r.k_per_s * body.mass / (c.air_density * u);  // k = rho u c_D A / (2 m)
    *lo = std::min(*lo, cd_area);
    *hi = std::max(*hi, cd_area);
  }
}

TEST(EffectiveDragArea, HolzerSommerfeldMatchesTheHandValues) {
  EXPECT_NEAR(fluid::HolzerSommerfeldCd(5000.0, 1.0, 1.0), 0.467226, 1e-6);
  const double phi = std::pow(2.0, 2.0 / 3.0) / 2.0;
  EXPECT_NEAR(phi, 0.793701, 1e-6);
  EXPECT_NEAR(fluid::HolzerSommerfeldCd(5000.0, phi, phi), 1.002403, 1e-6);
  EXPECT_NEAR(fluid::HolzerSommerfeldCd(5000.0, phi, 2.0 * phi), 0.528596, 1e-6);  // end-on
  EXPECT_NEAR(HandHolzerSommerfeld(5000.0, phi, phi), 1.002403, 1e-6);
}

TEST(EffectiveDragArea, ASphereHasOneDragAreaOfCdTimesItsCrossSection) {
  const SortingRunConfig c;
  const ShapeData d = SphereShape();
  ASSERT_NEAR(d.equivalent_diameter(), 2.0 * kR, 1e-15);
  ASSERT_NEAR(d.sphericity(), 1.0, 1e-12);
  const double re = LookupReynolds(c, 2.0 * kR);
  // The Newton regime: PHYSICS.md §4 expects Re of about 3e3 to 3e4 in the jet, from a
  // rough 130 m/s at 3 cm; a 4 mm particle at rest in a faster momentum-equivalent jet
  // (168 m/s at 3 cm when this was written) sees up to ~4.5e4, hence the wider bound.
  EXPECT_GT(re, 3e3);
  EXPECT_LT(re, 1e5);
  const double hand = (24.0 / re + 3.0 / std::sqrt(re) + 0.42) * kPi * kR * kR;
  double lo = 0.0, hi = 0.0;
  EffectiveDragAreas(c, d, &lo, &hi);
  std::printf("sphere r = 2 mm: Re %.0f, c_D A hand %.6e m^2, lookup [%.6e, %.6e]\n", re, hand, lo, hi);
  EXPECT_NEAR(lo / hand, 1.0, 5e-3);
  EXPECT_NEAR(hi / hand, 1.0, 5e-3);
  double lo3 = 0.0, hi3 = 0.0;
  ThreeDExtremes(c, d, &lo3, &hi3);
  EXPECT_NEAR(lo / lo3, 1.0, 1e-12);
  EXPECT_NEAR(hi / hi3, 1.0, 1e-12);
}

TEST(EffectiveDragArea, ADumbbellSpansEndOnToBroadsideAsByHand) {
  for (DragAreaKind kind : {DragAreaKind::kProjection, DragAreaKind::kEquivalentSphere}) {
    SortingRunConfig c;
    c.drag_area = kind;
    const ShapeData d = DumbbellShape();
    const double d_eq = std::cbrt(2.0) * 2.0 * kR;
    ASSERT_NEAR(d.equivalent_diameter(), d_eq, 1e-15);
    const double phi = std::pow(2.0, 2.0 / 3.0) / 2.0;
    ASSERT_NEAR(d.sphericity(), phi, 1e-9);
    const double re = LookupReynolds(c, d_eq);
    const double equivalent = 0.25 * kPi * d_eq * d_eq;
    double hand_lo = std::numeric_limits<double>::infinity(), hand_hi = 0.0;
    for (const Eigen::Vector3d& dir : d.directions().directions()) {
      const double a = DumbbellArea(dir);
      EXPECT_NEAR(d.ProjectionArea(dir) / a, 1.0, 5e-3) << dir.transpose();
      const double cd_area =
          HandHolzerSommerfeld(re, phi, equivalent / a) * (kind == DragAreaKind::kProjection ? a : equivalent);
      hand_lo = std::min(hand_lo, cd_area);
      hand_hi = std::max(hand_hi, cd_area);
    }
    // With A_perp the drag area grows with the seen area (c_D A = (...) A + C A^2 / A_eq):
    // the table's extremes lie near end-on and broadside.
    double lo = 0.0, hi = 0.0;
    EffectiveDragAreas(c, d, &lo, &hi);
    std::printf("dumbbell (%s): Re %.0f, c_D A hand [%.6e, %.6e] m^2, lookup [%.6e, %.6e]\n",
                kind == DragAreaKind::kProjection ? "A_perp" : "equivalent sphere", re, hand_lo, hand_hi, lo, hi);
    EXPECT_NEAR(lo / hand_lo, 1.0, 5e-3);
    EXPECT_NEAR(hi / hand_hi, 1.0, 5e-3);
    if (kind == DragAreaKind::kProjection) {
      // Broadside exactly: the table has no direction exactly normal to the axis, so only
      // bound the largest: at most the broadside value, at least 97 % of it.
      const double broadside = HandHolzerSommerfeld(re, phi, phi) * 2.0 * kPi * kR * kR;
      EXPECT_LE(hi, broadside * 1.005);
      EXPECT_GE(hi, broadside * 0.97);
    }
    double lo3 = 0.0, hi3 = 0.0;
    ThreeDExtremes(c, d, &lo3, &hi3);
    EXPECT_NEAR(lo / lo3, 1.0, 1e-12);
    EXPECT_NEAR(hi / hi3, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace sorter::engine::sorting
