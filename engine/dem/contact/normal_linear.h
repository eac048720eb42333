// Linear spring-dashpot normal force, repulsive only (PHYSICS.md §3, seed Eq. 3):
//
//     F_n = max(0, k_n delta - gamma_n v_n) n        (v_n = v_rel . n < 0 on approach)
//
// Coefficients from the pair's COR e and contact time t_c. Two conventions:
//
//  "uncorrected" (textbook, the seed's formulas):
//      k_n = m* (pi^2 + ln^2 e) / t_c^2,   gamma_n = -2 m* ln e / t_c
//    exact only if the contact lasted until the overlap returns to zero, i.e. if the force
//    were allowed to pull. With the cut at zero force the contact ends earlier, while the
//    spheres still overlap and separate, so the real COR is higher (0.3 -> 0.40).
//
//  "corrected" (DEFAULT): k_n, gamma_n chosen so that the cut-at-zero contact has exactly
//    COR e and duration t_c. The COR a user asks for is the COR they get.
//
// The cut contact, exactly. With x the overlap, m* x'' + gamma x' + k x = 0, x(0) = 0,
// x'(0) = v0, beta = gamma/(2 m*), omega0^2 = k/m*. The contact ends at the first t > 0
// where the force k x + gamma x' is zero (not x = 0). Underdamped (beta < omega0,
// omega = sqrt(omega0^2 - beta^2)): x = (v0/omega) e^{-beta t} sin(omega t), and
// k x + gamma x' = 0 becomes (omega^2 - beta^2) sin(omega t) + 2 beta omega cos(omega t) = 0,
// so
//     t_c = (pi - atan2(2 beta omega, omega^2 - beta^2)) / omega.
// At t_c, x' = -(omega0^2/(2 beta)) x and sin(omega t_c) = 2 beta omega / omega0^2, which
// gives exactly
//     e = |x'(t_c)| / v0 = exp(-beta t_c).
// Overdamped (beta > omega0, s = sqrt(beta^2 - omega0^2)): the force still returns to zero,
// at t_c = 2 acosh(beta/omega0) / s, and again e = exp(-beta t_c). Critical: t_c = 2/beta,
// e = e^-2. (Schwager & Poeschel 2007, Phys. Rev. E 75, 051304, in other notation.)
//
// In the damping ratio zeta = beta/omega0 both omega0 t_c = f(zeta) and e = exp(-zeta f(zeta))
// are dimensionless; e falls monotonically from 1 (zeta = 0) to 0 (zeta -> inf), so the
// corrected convention solves e(zeta) = e_target by bisection once per pair, then
// omega0 = f(zeta)/t_c.
#pragma once

#include <string_view>

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

enum class NormalConvention { kCorrected, kUncorrected };

// COR and duration of a cut-at-zero linear spring-dashpot contact.
struct CutContact {
  double restitution = 0.0;  // e = separation speed / approach speed [-]
  double duration = 0.0;     // s, from touch until the force returns to zero
};

// Exact result for stiffness k [N/m], damping gamma [N s/m], effective mass m [kg].
// REQUIRES: k > 0, gamma >= 0, m > 0.
CutContact ExactCutContact(double k, double gamma, double m);

// The spring and dashpot of one contact, k_n [N/m] and gamma_n [N s/m].
struct NormalSpringDashpot {
  double k = 0.0;
  double gamma = 0.0;
};

// The seed's textbook formulas. REQUIRES: 0 < e <= 1, t_c > 0, m > 0.
NormalSpringDashpot UncorrectedCoefficients(double e, double t_c, double m);

// k, gamma such that the cut contact has exactly COR e and duration t_c (to ~1e-14
// relative). REQUIRES: 0 < e <= 1, t_c > 0, m > 0.
NormalSpringDashpot CorrectedCoefficients(double e, double t_c, double m);

class LinearSpringDashpotNormal final : public NormalModel {
 public:
  explicit LinearSpringDashpotNormal(NormalConvention convention) : convention_(convention) {}
  std::string_view name() const override { return "linear_spring_dashpot"; }
  NormalConvention convention() const { return convention_; }
  EngineError Prepare(PairCoefficients* out) const override;
  NormalResult Compute(const ContactGeometry& g, const PairCoefficients& c) const override;

 private:
  NormalConvention convention_;
};

}  // namespace sorter::engine
