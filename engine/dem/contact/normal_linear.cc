#include "engine/dem/contact/normal_linear.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/dem/contact/linear_coulomb_law.h"

namespace sorter::engine {
namespace {

// omega0 t_c of the cut contact as a function of the damping ratio zeta (derivation in the
// header). Written so that neither branch cancels near zeta = 1: for y > 0,
// pi - atan2(y, x) = atan2(y, -x), and ln((zeta + s)/(zeta - s)) = 2 acosh(zeta).
double ScaledDuration(double zeta) {
  if (zeta < 1.0) {
    const double w = std::sqrt((1.0 - zeta) * (1.0 + zeta));
    if (w == 0.0) return 2.0;
    return std::atan2(2.0 * zeta * w, 2.0 * zeta * zeta - 1.0) / w;
  }
  if (zeta == 1.0) return 2.0;
  const double s = std::sqrt((zeta - 1.0) * (zeta + 1.0));
  return 2.0 * std::acosh(zeta) / s;
}

double RestitutionOfZeta(double zeta) { return std::exp(-zeta * ScaledDuration(zeta)); }

}  // namespace

CutContact ExactCutContact(double k, double gamma, double m) {
  assert(k > 0.0 && gamma >= 0.0 && m > 0.0);
  const double omega0 = std::sqrt(k / m);
  const double zeta = gamma / (2.0 * std::sqrt(k * m));
  const double f = ScaledDuration(zeta);
  return {std::exp(-zeta * f), f / omega0};
}

NormalSpringDashpot UncorrectedCoefficients(double e, double t_c, double m) {
  assert(e > 0.0 && e <= 1.0 && t_c > 0.0 && m > 0.0);
  const double ln_e = std::log(e);
  const double pi = std::numbers::pi;
  return {m * (pi * pi + ln_e * ln_e) / (t_c * t_c), -2.0 * m * ln_e / t_c};
}

NormalSpringDashpot CorrectedCoefficients(double e, double t_c, double m) {
  assert(e > 0.0 && e <= 1.0 && t_c > 0.0 && m > 0.0);
  double zeta = 0.0;
  if (e < 1.0) {
    // Bracket: e(zeta) decreases monotonically, and e ~ 1/(4 zeta^2) for large zeta.
    double lo = 0.0;
    double hi = 1.0;
    while (RestitutionOfZeta(hi) > e) {
      lo = hi;
      hi *= 2.0;
    }
    // Bisection to the last bit: cheap (once per pair) and needs no derivative.
    for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (RestitutionOfZeta(mid) > e ? lo : hi) = mid;
    }
    zeta = 0.5 * (lo + hi);
  }
  const double omega0 = ScaledDuration(zeta) / t_c;
  return {m * omega0 * omega0, 2.0 * m * zeta * omega0};
}

EngineError LinearSpringDashpotNormal::Prepare(PairCoefficients* out) const {
  const ContactPairParams& p = out->params;
  if (!(p.restitution > 0.0 && p.restitution <= 1.0)) {
    return EngineError::Invalid("restitution must be in (0, 1], got " +
                                std::to_string(p.restitution));
  }
  if (!(p.contact_time > 0.0)) {
    return EngineError::Invalid("contact_time must be > 0 s, got " +
                                std::to_string(p.contact_time));
  }
  // Per unit effective mass: both coefficients are linear in m*.
  const NormalSpringDashpot unit = convention_ == NormalConvention::kCorrected
                                       ? CorrectedCoefficients(p.restitution, p.contact_time, 1.0)
                                       : UncorrectedCoefficients(p.restitution, p.contact_time, 1.0);
  out->k_n_per_mass = unit.k;
  out->gamma_n_per_mass = unit.gamma;
  return EngineError::Ok();
}

NormalResult LinearSpringDashpotNormal::Compute(const ContactGeometry& g,
                                                const PairCoefficients& c) const {
  NormalResult r;
  r.k_n = g.m_eff * c.k_n_per_mass;
  r.gamma_n = g.m_eff * c.gamma_n_per_mass;
  r.force = contact_law::LinearNormalForce<contact_law::ScalarLanes>(r.k_n, r.gamma_n, g.delta, g.v_n);
  return r;
}

}  // namespace sorter::engine
