// Exact-value tests of the cut-at-zero linear spring-dashpot closed forms (normal_linear.h).
// Tolerances: the closed forms are evaluated in double precision with a bisection to the
// last bit, so round trips hold to ~1e-12 relative; the Schwager & Poeschel comparisons are
// against their quoted two-digit values, hence 0.01.
#include "engine/dem/contact/normal_linear.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(NormalLinearClosedForm, UndampedLastsHalfAPeriodAndIsElastic) {
  const double k = 1e4, m = 0.01;
  const CutContact c = ExactCutContact(k, 0.0, m);
  EXPECT_DOUBLE_EQ(c.restitution, 1.0);
  EXPECT_NEAR(c.duration, kPi / std::sqrt(k / m), 1e-15);
}

TEST(NormalLinearClosedForm, WeakDampingTendsToHalfPeriod) {
  // e -> 1: duration -> pi/omega0; the first-order correction is -2 beta/omega0^2, so at
  // zeta = 1e-7 the relative difference is ~1e-7.
  const double k = 1e4, m = 0.01;
  const double gamma = 2e-7 * std::sqrt(k * m);
  const CutContact c = ExactCutContact(k, gamma, m);
  EXPECT_NEAR(c.duration * std::sqrt(k / m) / kPi, 1.0, 1e-6);
  EXPECT_NEAR(c.restitution, 1.0, 1e-6);
}

TEST(NormalLinearClosedForm, CriticalDampingGivesEMinus2) {
  // zeta = 1: x = v0 t e^{-omega0 t}; force k x + gamma x' = 0 at t = 2/omega0, where
  // e = exp(-2) exactly.
  const double k = 2.5e3, m = 0.004;
  const double gamma = 2.0 * std::sqrt(k * m);
  const CutContact c = ExactCutContact(k, gamma, m);
  EXPECT_NEAR(c.restitution, std::exp(-2.0), 1e-14);
  EXPECT_NEAR(c.duration, 2.0 / std::sqrt(k / m), 1e-15);
}

TEST(NormalLinearClosedForm, ContinuousAcrossCriticalDamping) {
  const double k = 2.5e3, m = 0.004;
  const double gc = 2.0 * std::sqrt(k * m);
  const CutContact lo = ExactCutContact(k, gc * (1.0 - 1e-9), m);
  const CutContact hi = ExactCutContact(k, gc * (1.0 + 1e-9), m);
  const CutContact mid = ExactCutContact(k, gc, m);
  EXPECT_NEAR(lo.restitution, mid.restitution, 1e-8);
  EXPECT_NEAR(hi.restitution, mid.restitution, 1e-8);
  EXPECT_NEAR(lo.duration / mid.duration, 1.0, 1e-8);
  EXPECT_NEAR(hi.duration / mid.duration, 1.0, 1e-8);
}

TEST(NormalLinearClosedForm, UncorrectedIsExactForTheUncutOscillator) {
  // The textbook formulas: omega = pi/t_c and e = exp(-beta t_c) for the contact that ends at
  // x = 0 (a half period of the damped oscillator).
  const double e = 0.3, tc = 5e-4, m = 0.02;
  const NormalSpringDashpot s = UncorrectedCoefficients(e, tc, m);
  const double beta = s.gamma / (2.0 * m);
  const double omega = std::sqrt(s.k / m - beta * beta);
  EXPECT_NEAR(omega * tc, kPi, 1e-12);
  EXPECT_NEAR(std::exp(-beta * kPi / omega), e, 1e-14);
}

TEST(NormalLinearClosedForm, CutContactOfTextbookCoefficientsMatchesSchwagerPoeschel) {
  // Schwager & Poeschel 2007: target 0.3 gives about 0.40, 0.5 about 0.55.
  const double tc = 5e-4, m = 0.02;
  const NormalSpringDashpot s3 = UncorrectedCoefficients(0.3, tc, m);
  const NormalSpringDashpot s5 = UncorrectedCoefficients(0.5, tc, m);
  const CutContact c3 = ExactCutContact(s3.k, s3.gamma, m);
  const CutContact c5 = ExactCutContact(s5.k, s5.gamma, m);
  EXPECT_NEAR(c3.restitution, 0.40, 0.01);
  EXPECT_NEAR(c5.restitution, 0.55, 0.01);
  // The cut contact ends before the overlap returns to zero.
  EXPECT_LT(c3.duration, tc);
  EXPECT_LT(c5.duration, tc);
}

TEST(NormalLinearClosedForm, CorrectedRoundTripsThroughTheClosedForm) {
  const double tc = 5e-4, m = 0.013;
  // Across both branches: e < exp(-2) ~ 0.135 is overdamped.
  for (double e : {0.001, 0.05, 0.1, 0.135, 0.136, 0.19, 0.3, 0.5, 0.9, 0.999, 1.0}) {
    const NormalSpringDashpot s = CorrectedCoefficients(e, tc, m);
    const CutContact c = ExactCutContact(s.k, s.gamma, m);
    EXPECT_NEAR(c.restitution / e, 1.0, 1e-12) << "e = " << e;
    EXPECT_NEAR(c.duration / tc, 1.0, 1e-12) << "e = " << e;
  }
}

TEST(NormalLinearClosedForm, SameCoefficientsOnAWallGiveADifferentContact) {
  // A wall has m* = m_i, twice the m* of an equal-mass pair: k and gamma derived for the pair
  // give a longer, different contact on the wall (PHYSICS.md §3: derive them per pair).
  const double m = 0.02, e = 0.5, tc = 5e-4;
  const NormalSpringDashpot pair = CorrectedCoefficients(e, tc, 0.5 * m);
  const CutContact on_wall = ExactCutContact(pair.k, pair.gamma, m);
  // omega0 and zeta both fall by 1/sqrt 2: a longer contact and a livelier bounce.
  EXPECT_GT(on_wall.duration, 1.2 * tc);
  EXPECT_GT(on_wall.restitution, e + 0.05);
}

}  // namespace
}  // namespace sorter::engine
