// Tangential spring with Coulomb cap (tangential_coulomb.h). The model is algebraic per
// step, so the checks are exact up to round-off: 1e-12 relative.
#include "engine/dem/contact/tangential_coulomb.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {

struct Fixture {
  ContactGeometry g;
  PairCoefficients c;
  NormalResult normal;
  Fixture() {
    g.n = Eigen::Vector3d::UnitZ();
    g.delta = 1e-5;
    g.m_eff = 0.01;
    g.dt = 1e-5;
    c.params.sliding_friction = 0.5;
    c.params.poisson_ratio = 0.25;
    normal.force = 10.0;
    normal.k_n = 1e5;
  }
};

TEST(TangentialCoulomb, StiffnessRatioFromPoisson) {
  EXPECT_NEAR(TangentialStiffnessRatio(0.25), 2.0 * 0.75 / 1.75, 1e-15);
  EXPECT_DOUBLE_EQ(TangentialStiffnessRatio(0.0), 1.0);
}

TEST(TangentialCoulomb, BelowTheLimitIsALinearSpringOnXi) {
  Fixture f;
  ContactState s;
  const CoulombSpringTangential model;
  f.g.v_t = Eigen::Vector3d(1e-3, 2e-3, 0.0);
  TangentialResult r;
  for (int k = 0; k < 5; ++k) r = model.Compute(f.g, f.c, f.normal, &s);
  EXPECT_FALSE(r.sliding);
  EXPECT_NEAR(r.k_t, 1e5 * TangentialStiffnessRatio(0.25), 1e-9);
  EXPECT_TRUE(s.xi.isApprox(5.0 * f.g.dt * f.g.v_t, 1e-12));
  EXPECT_TRUE(r.force.isApprox(-r.k_t * s.xi, 1e-12));
}

TEST(TangentialCoulomb, SlidingIsCappedAtMuFnAndTruncatesXi) {
  Fixture f;
  ContactState s;
  const CoulombSpringTangential model;
  f.normal.k_n = 1e7;
  f.g.v_t = Eigen::Vector3d(3.0, -4.0, 0.0);  // k_t |v_t| dt ~ 430 N >> mu F_n = 5 N
  for (int k = 0; k < 3; ++k) {
    const TangentialResult r = model.Compute(f.g, f.c, f.normal, &s);
    EXPECT_TRUE(r.sliding);
    EXPECT_NEAR(r.force.norm(), 0.5 * 10.0, 1e-12);
    EXPECT_TRUE(r.force.normalized().isApprox(-f.g.v_t.normalized(), 1e-12));
    // Truncated: the spring holds exactly the capped force, no more.
    EXPECT_TRUE(s.xi.isApprox(-r.force / r.k_t, 1e-12));
    EXPECT_NEAR(s.xi.norm(), 5.0 / r.k_t, 1e-12 * s.xi.norm());
  }
}

TEST(TangentialCoulomb, HistoryTurnsWithTheTangentPlane) {
  // n turns by 90 degrees about y in 900 steps with no slip: |xi| is preserved and xi stays
  // perpendicular to n, ending along -z as the rigid rotation of +x.
  Fixture f;
  f.normal.force = 1e9;  // never at the cap
  ContactState s;
  s.xi = Eigen::Vector3d(2e-6, 0.0, 0.0);
  const CoulombSpringTangential model;
  const int steps = 900;
  for (int k = 1; k <= steps; ++k) {
    const double th = 0.5 * std::numbers::pi * k / steps;
    f.g.n = Eigen::Vector3d(std::sin(th), 0.0, std::cos(th));
    model.Compute(f.g, f.c, f.normal, &s);
    ASSERT_NEAR(s.xi.norm(), 2e-6, 1e-12 * 2e-6) << "step " << k;
    ASSERT_NEAR(s.xi.dot(f.g.n), 0.0, 1e-12 * 2e-6) << "step " << k;
  }
  // Small-step projection drifts the direction by O(step angle^2) in total; here ~1e-6.
  EXPECT_TRUE(s.xi.normalized().isApprox(-Eigen::Vector3d::UnitZ(), 1e-5));
}

TEST(TangentialCoulomb, DampingOptionAddsViscousPart) {
  Fixture f;
  f.c.params.tangential_damping_ratio = 0.5;
  ContactState s;
  f.g.v_t = Eigen::Vector3d(1e-3, 0.0, 0.0);
  const TangentialResult r = CoulombSpringTangential().Compute(f.g, f.c, f.normal, &s);
  const double gamma_t = 0.5 * 2.0 * std::sqrt(f.g.m_eff * r.k_t);
  EXPECT_TRUE(r.force.isApprox(-r.k_t * s.xi - gamma_t * f.g.v_t, 1e-12));
}

}  // namespace
}  // namespace sorter::engine
