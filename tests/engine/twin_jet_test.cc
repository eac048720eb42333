#include "engine/fluid/twin_jet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {

constexpr double kGamma = 1.4, kR = 287.05;

TEST(OutletExitVelocity, ChokedAtTheSeedsSupplyPressureIsTheThroatSoundSpeed) {
  // 1.5 bar gauge: p_amb/p0 = 0.40 < 0.528, so the outlet is choked and the exit speed
  // is the speed of sound at T* = 2 T0 / (gamma + 1). PHYSICS.md quotes ~313 m/s.
  const double t0 = 293.15;
  const double expected = std::sqrt(kGamma * kR * t0 * 2.0 / (kGamma + 1.0));
  EXPECT_NEAR(OutletExitVelocity(1.5e5, 101325.0, t0), expected, 1e-9);
  EXPECT_NEAR(expected, 313.0, 1.0);
}

TEST(OutletExitVelocity, SmallPressureDifferenceGivesBernoulli) {
  // At 100 Pa the flow is incompressible to 1e-3: u = sqrt(2 dp / rho0).
  const double p_amb = 101325.0, dp = 100.0, t0 = 293.15;
  const double rho0 = (p_amb + dp) / (kR * t0);
  EXPECT_NEAR(OutletExitVelocity(dp, p_amb, t0) / std::sqrt(2.0 * dp / rho0), 1.0, 1e-3);
}

TEST(TwinJet, FarFieldSpeedFallsAsOneOverDistance) {
  const TwinJet jet{TwinJetConfig{}};
  // Far beyond the merging zone the outlets' offset no longer matters (its factor
  // exp(-ln2 a^2/4 / r_h^2) is within 1e-3 of 1 at 0.4 m), so u(2s)/u(s) = 1/2.
  EXPECT_NEAR(jet.SliceSpeed(0.8, 0.0) / jet.SliceSpeed(0.4, 0.0), 0.5, 1e-3);
}

TEST(TwinJet, MatchesTheRoughAxisEstimatesOfThePhysicsSpec) {
  // PHYSICS.md §4: a rough far-field estimate of one choked outlet on its axis is 130 m/s
  // at 3 cm and 80 m/s at 5 cm; a rough estimate, so 10 %. It holds for the default
  // momentum-equivalent source (u0 d_eq = sqrt(4 J / (pi rho_a)), J = 0.44 N), not for the
  // sonic exit speed at ambient density, whose J is about half.
  const TwinJet jet{TwinJetConfig{}};
  EXPECT_NEAR(jet.CentrelineSpeedSingle(0.03), 130.0, 0.10 * 130.0);
  EXPECT_NEAR(jet.CentrelineSpeedSingle(0.05), 80.0, 0.10 * 80.0);
  TwinJetConfig sonic;
  sonic.source = JetSourceModel::kSonicAtAmbientDensity;
  EXPECT_LT(TwinJet(sonic).CentrelineSpeedSingle(0.03), 0.8 * 130.0);
}

TEST(TwinJet, SingleJetMomentumFluxIsConservedAlongTheAxis) {
  // A free jet carries constant momentum flux J = integral rho u^2 dA. For the
  // self-similar Gaussian profile J = rho u_c^2 pi r_h^2 / (2 ln 2); integrate numerically.
  const TwinJet jet{TwinJetConfig{}};
  auto flux = [&](double s) {
    const double rh = jet.HalfWidth(s), uc = jet.CentrelineSpeedSingle(s);
    double sum = 0.0;
    const int n = 20000;
    const double rmax = 6.0 * rh, dr = rmax / n;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * dr;
      const double u = uc * std::exp(-std::numbers::ln2 * r * r / (rh * rh));
      sum += u * u * 2.0 * std::numbers::pi * r * dr;
    }
    return sum;
  };
  EXPECT_NEAR(flux(0.05) / flux(0.1), 1.0, 1e-9);
  EXPECT_NEAR(flux(0.03) / flux(0.08), 1.0, 1e-9);
}

TEST(JetSlice2D, CouplingRegionIsWhereTheProfileExceedsTheCutoff) {
  const TwinJet jet{TwinJetConfig{}};
  const JetSlice2D slice(jet, JetPose::FromAngle(0.0, 0.0, 90.0));  // blowing straight up
  const double s = 0.04, edge = jet.cutoff_factor() * jet.HalfWidth(s);
  EXPECT_TRUE(slice.Inside({0.0, s}));
  EXPECT_TRUE(slice.Inside({0.99 * edge, s}));
  EXPECT_FALSE(slice.Inside({1.01 * edge, s}));
  EXPECT_FALSE(slice.Inside({0.0, -0.001}));                      // behind the outlet
  EXPECT_FALSE(slice.Inside({0.0, jet.field_length() + 0.001}));  // past the field box
  // At the edge the slice profile has fallen to the cutoff fraction of its axis value.
  const double ratio = jet.SliceSpeed(s, edge) / jet.SliceSpeed(s, 0.0);
  EXPECT_NEAR(ratio, TwinJetConfig{}.cutoff_fraction, 1e-12);
  // The air blows along the axis.
  const Eigen::Vector2d u = slice.Velocity({0.0, s});
  EXPECT_NEAR(u.x(), 0.0, 1e-12);
  EXPECT_GT(u.y(), 50.0);
  Eigen::Vector2d lo, hi;
  slice.Bounds(&lo, &hi);
  EXPECT_LE(lo.y(), 0.0);
  EXPECT_GE(hi.y(), jet.field_length());
}

}  // namespace
}  // namespace sorter::engine
