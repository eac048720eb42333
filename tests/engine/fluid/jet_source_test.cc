// The jet's source models (engine/fluid/jet_source.h) against gas dynamics by hand and the
// numbers PHYSICS.md §4 quotes for the seed's supply (1.5 bar gauge, 1.6 mm outlets, 20 degC).
#include "engine/fluid/jet_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/fluid/analytic_twin_jet_field.h"

namespace sorter::engine {
namespace {

constexpr double kGamma = 1.4, kR = 287.05, kAmbient = 101325.0, kT0 = 293.15, kD = 1.6e-3;
const double kArea = 0.25 * std::numbers::pi * kD * kD;
const double kRhoAmbient = kAmbient / (kR * kT0);

JetSource Seed(JetSourceModel model, double pressure = 1.5e5) {
  JetSupply s;
  s.model = model;
  s.supply_pressure = pressure;
  return ResolveJetSource(s);
}

TEST(JetSource, ChokedMomentumIsExitMomentumPlusPressureThrust) {
  // By hand: p0 = 2.513 bar, p* = 0.5283 p0, T* = 2 T0 / 2.4, u* = sqrt(gamma R T*),
  // rho* = p* / (R T*), J = rho* u*^2 A + (p* - p_a) A. PHYSICS.md: about 0.44 N.
  const double p0 = kAmbient + 1.5e5, p_star = p0 * std::pow(2.0 / 2.4, 3.5), t_star = kT0 * 2.0 / 2.4;
  const double u_star = std::sqrt(kGamma * kR * t_star), rho_star = p_star / (kR * t_star);
  const double expected = rho_star * u_star * u_star * kArea + (p_star - kAmbient) * kArea;
  const JetSource j = Seed(JetSourceModel::kChokedMomentum);
  EXPECT_TRUE(j.choked);
  EXPECT_NEAR(j.momentum_flux, expected, 1e-12);
  EXPECT_NEAR(j.momentum_flux, 0.44, 0.01);
  // Blown at the fully expanded speed (PHYSICS.md: about 367 m/s) from the diameter that
  // carries J in ambient air: rho_a u_e^2 pi d_eq^2 / 4 = J, exactly.
  EXPECT_NEAR(j.exit_velocity, 367.0, 1.0);
  EXPECT_NEAR(kRhoAmbient * j.exit_velocity * j.exit_velocity * 0.25 * std::numbers::pi * j.diameter * j.diameter,
              j.momentum_flux, 1e-12);
  EXPECT_NEAR(j.diameter, 1.85e-3, 0.01e-3);
  EXPECT_STREQ(j.name, "choked_momentum");
}

TEST(JetSource, SonicAtAmbientDensityUndercountsTheChokedOutletAboutTwofold) {
  const JetSource sonic = Seed(JetSourceModel::kSonicAtAmbientDensity);
  EXPECT_NEAR(sonic.exit_velocity, 313.0, 1.0);
  EXPECT_EQ(sonic.diameter, kD);
  EXPECT_NEAR(sonic.momentum_flux, kRhoAmbient * sonic.exit_velocity * sonic.exit_velocity * kArea, 1e-15);
  EXPECT_NEAR(sonic.momentum_flux, 0.24, 0.01);  // PHYSICS.md
  const double ratio = Seed(JetSourceModel::kChokedMomentum).momentum_flux / sonic.momentum_flux;
  EXPECT_GT(ratio, 1.7);
  EXPECT_LT(ratio, 2.0);
}

TEST(JetSource, IncompressibleReadingsAreBernoulliAtGaugeOrAbsolutePressure) {
  const JetSource gauge = Seed(JetSourceModel::kIncompressibleGauge);
  EXPECT_NEAR(gauge.exit_velocity, std::sqrt(2.0 * 1.5e5 / kRhoAmbient), 1e-9);  // ~499 m/s
  EXPECT_NEAR(gauge.momentum_flux, 2.0 * 1.5e5 * kArea, 1e-15);                  // rho u^2 A = 2 dp A
  const JetSource absolute = Seed(JetSourceModel::kIncompressibleAbsolute);
  const double dp = 1.5e5 - kAmbient;                                            // "1.5 bar" absolute
  EXPECT_NEAR(absolute.exit_velocity, std::sqrt(2.0 * dp / kRhoAmbient), 1e-9);  // ~284 m/s
  EXPECT_NEAR(absolute.momentum_flux, 2.0 * dp * kArea, 1e-15);
  EXPECT_FALSE(gauge.choked);
  EXPECT_EQ(gauge.diameter, kD);
}

TEST(JetSource, AtASmallPressureDifferenceEveryCompressibleReadingIsBernoulli) {
  // 100 Pa: the flow is incompressible to 1e-3, so the momentum-equivalent source carries
  // 2 dp A and its diameter is the outlet's (rho_e = rho_a to 1e-3).
  const JetSource j = Seed(JetSourceModel::kChokedMomentum, 100.0);
  EXPECT_FALSE(j.choked);
  EXPECT_NEAR(j.momentum_flux / (2.0 * 100.0 * kArea), 1.0, 2e-3);
  EXPECT_NEAR(j.diameter / kD, 1.0, 1e-3);
}

TEST(JetSource, AGivenExitVelocityOverridesTheModel) {
  JetSupply s;
  s.exit_velocity = 200.0;
  const JetSource j = ResolveJetSource(s);
  EXPECT_STREQ(j.name, "given_exit_velocity");
  EXPECT_EQ(j.exit_velocity, 200.0);
  EXPECT_EQ(j.diameter, kD);
  EXPECT_NEAR(j.momentum_flux, kRhoAmbient * 200.0 * 200.0 * kArea, 1e-15);
}

TEST(JetSource, FarFieldSpeedDependsOnTheMomentumFluxAlone) {
  // A self-similar jet's far field is u_c = B u0 d / s = B sqrt(4 J / (pi rho_a)) / s: the
  // analytic jet built from each source must follow its J.
  for (JetSourceModel m : {JetSourceModel::kChokedMomentum, JetSourceModel::kSonicAtAmbientDensity,
                           JetSourceModel::kIncompressibleGauge, JetSourceModel::kIncompressibleAbsolute}) {
    TwinJetConfig c;
    c.source = m;
    const TwinJet jet(c);
    const double s = 0.06;
    const double expected = c.decay_constant * std::sqrt(4.0 * jet.source().momentum_flux / (std::numbers::pi * kRhoAmbient)) / s;
    EXPECT_NEAR(jet.CentrelineSpeedSingle(s), expected, 1e-9 * expected) << JetSourceModelName(m);
  }
}

TEST(JetSource, TheAbsoluteReadingNeedsASupplyAboveAmbient) {
  TwinJetConfig c;
  c.source = JetSourceModel::kIncompressibleAbsolute;
  c.supply_pressure_gauge = 0.9e5;
  const EngineError e = fluid::ValidateTwinJetConfig(c);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.message.find("jet.supply_pressure_gauge"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("absolute"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine
