// The drag law: Hoelzer-Sommerfeld c_D at the sphere check values, Di Felice's chi, and the
// relaxation rate k assembled from them with both reference areas and a porosity.
#include "engine/fluid/drag_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine::fluid {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(HolzerSommerfeldCd, SphereCheckValues) {
  // PHYSICS.md §4 quotes 3-4 digits for phi = phi_perp = 1 (c_D = 24/Re + 3/sqrt(Re) +
  // 0.42), hence 0.5 %.
  EXPECT_NEAR(HolzerSommerfeldCd(1.0, 1.0, 1.0), 27.42, 0.005 * 27.42);
  EXPECT_NEAR(HolzerSommerfeldCd(100.0, 1.0, 1.0), 0.960, 0.005 * 0.960);
  EXPECT_NEAR(HolzerSommerfeldCd(1000.0, 1.0, 1.0), 0.539, 0.005 * 0.539);
  // And the closed sphere form itself, to rounding, at a Re in the jet's range.
  EXPECT_NEAR(HolzerSommerfeldCd(1e4, 1.0, 1.0), 24.0 / 1e4 + 3.0 / 100.0 + 0.42, 1e-15);
}

TEST(HolzerSommerfeldCd, NonSphericalTermsByHand) {
  // phi = 0.8, phi_perp = 0.6, Re = 500, each term evaluated separately:
  //   8/(500 sqrt 0.6) = 0.0206559, 16/(500 sqrt 0.8) = 0.0357771,
  //   3/(sqrt 500 0.8^0.75) = 0.1586057, 0.42 10^(0.4 (-log10 0.8)^0.2)/0.6 = 1.2471010;
  //   sum 1.4621397 (7 digits, hence 1e-6 relative).
  EXPECT_NEAR(HolzerSommerfeldCd(500.0, 0.8, 0.6) / 1.4621397, 1.0, 1e-6);
  // A less spherical, more broadside particle has more drag.
  EXPECT_GT(HolzerSommerfeldCd(500.0, 0.7, 0.6), HolzerSommerfeldCd(500.0, 0.8, 0.6));
  EXPECT_GT(HolzerSommerfeldCd(500.0, 0.8, 0.5), HolzerSommerfeldCd(500.0, 0.8, 0.6));
  // Sampling noise above 1 counts as a sphere in the Newton term (no NaN).
  EXPECT_NEAR(HolzerSommerfeldCd(1e4, 1.0 + 1e-9, 1.0), HolzerSommerfeldCd(1e4, 1.0, 1.0), 1e-8);
}

TEST(DiFeliceExponent, KnownValues) {
  // At log10 Re = 1.5 the Gaussian is 1: chi = 3.7 - 0.65 = 3.05 exactly.
  EXPECT_EQ(DiFeliceExponent(std::pow(10.0, 1.5)), 3.7 - 0.65);
  EXPECT_NEAR(DiFeliceExponent(std::pow(10.0, 1.5)), 3.05, 1e-15);
  // One decade either side: exp(-1/2), symmetric in log10 Re.
  const double one_decade = 3.7 - 0.65 * std::exp(-0.5);
  EXPECT_NEAR(DiFeliceExponent(std::pow(10.0, 0.5)), one_decade, 1e-14);
  EXPECT_NEAR(DiFeliceExponent(std::pow(10.0, 2.5)), one_decade, 1e-14);
  // Far from it, 3.7; at Re = 0 too (no NaN).
  EXPECT_NEAR(DiFeliceExponent(1e10), 3.7, 1e-14);
  EXPECT_EQ(DiFeliceExponent(0.0), 3.7);
}

// A 4 mm brick sphere.
DragShape Sphere4mm() {
  const double d = 4e-3;
  return {2541.0 * kPi / 6.0 * d * d * d, d, 1.0};
}

TEST(ComputeDragRate, IsHalfRhoSpeedCdAOverMass) {
  const DragShape shape = Sphere4mm();
  const AirProperties air;
  const double a_perp = kPi / 4.0 * 16e-6;
  const Eigen::Vector3d u_rel(30.0, 0.0, -40.0);  // 50 m/s
  const DragRate r = ComputeDragRate(shape, a_perp, 1.0, u_rel, air);
  const double re = 1.2 * 4e-3 * 50.0 / 1.8e-5;
  EXPECT_NEAR(r.reynolds / re, 1.0, 1e-14);
  EXPECT_NEAR(r.cd / HolzerSommerfeldCd(re, 1.0, 1.0), 1.0, 1e-14);
  EXPECT_NEAR(r.chi, DiFeliceExponent(re), 1e-14);
  EXPECT_NEAR(r.k_per_s / (0.5 * 1.2 * 50.0 * r.cd * a_perp / shape.mass), 1.0, 1e-14);
  EXPECT_EQ(r.area, a_perp);
}

TEST(ComputeDragRate, ReferenceAreaAndPorosity) {
  const DragShape shape{5e-5, 3.6e-3, 0.8};
  const AirProperties air;
  const Eigen::Vector3d u_rel(0.0, 20.0, 0.0);
  const double a_perp = 1.4e-5, phi_perp = kPi / 4.0 * 3.6e-3 * 3.6e-3 / a_perp;
  const DragRate seed = ComputeDragRate(shape, a_perp, phi_perp, u_rel, air);
  const DragRate hs = ComputeDragRate(shape, a_perp, phi_perp, u_rel, air, 1.0, DragAreaReference::kEquivalentSphere);
  // Same c_D, the area swapped.
  EXPECT_EQ(seed.cd, hs.cd);
  EXPECT_NEAR(hs.k_per_s / seed.k_per_s, kPi / 4.0 * 3.6e-3 * 3.6e-3 / a_perp, 1e-14);
  // Porosity 0.7: Re scales by 0.7 and k by 0.7^(1 - chi(Re)) with c_D at that Re.
  const DragRate dense = ComputeDragRate(shape, a_perp, phi_perp, u_rel, air, 0.7);
  EXPECT_NEAR(dense.reynolds / seed.reynolds, 0.7, 1e-14);
  const double expected = 0.5 * 1.2 * 20.0 * HolzerSommerfeldCd(dense.reynolds, 0.8, phi_perp) * a_perp *
                          std::pow(0.7, 1.0 - DiFeliceExponent(dense.reynolds)) / shape.mass;
  EXPECT_NEAR(dense.k_per_s / expected, 1.0, 1e-13);
}

TEST(ComputeDragRate, FiniteStokesLimitAtZeroRelativeVelocity) {
  // |u_rel| c_D -> (8/sqrt(phi_perp) + 16/sqrt(phi)) eta/(rho d): k is continuous at 0.
  const DragShape shape = Sphere4mm();
  const AirProperties air;
  const double a_perp = kPi / 4.0 * 16e-6;
  const DragRate at_rest = ComputeDragRate(shape, a_perp, 1.0, Eigen::Vector3d::Zero(), air);
  const double stokes = 0.5 * 1.2 * 24.0 * 1.8e-5 / (1.2 * 4e-3) * a_perp / shape.mass;
  EXPECT_NEAR(at_rest.k_per_s / stokes, 1.0, 1e-14);
  EXPECT_TRUE(std::isinf(at_rest.cd));
  // 1 nm/s: the 3/sqrt(Re) term adds 3 sqrt(Re)/24 ~ 6e-5 of it.
  const DragRate creeping = ComputeDragRate(shape, a_perp, 1.0, Eigen::Vector3d(1e-9, 0, 0), air);
  EXPECT_NEAR(creeping.k_per_s / stokes, 1.0, 1e-3);
  EXPECT_GT(creeping.k_per_s, at_rest.k_per_s);
}

TEST(ValidateAirProperties, NamesTheField) {
  EXPECT_TRUE(ValidateAirProperties(AirProperties{}).ok());
  EXPECT_EQ(ValidateAirProperties({0.0, 1.8e-5}).message, "air.density: must be > 0 kg/m^3");
  EXPECT_EQ(ValidateAirProperties({1.2, -1.0}).message, "air.viscosity: must be > 0 Pa s");
}

}  // namespace
}  // namespace sorter::engine::fluid
