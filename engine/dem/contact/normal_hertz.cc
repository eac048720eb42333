#include "engine/dem/contact/normal_hertz.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <string>

namespace sorter::engine {
namespace {

// Step of the scaled integration. The elastic contact lasts 3.22 scaled units, so this is
// 16,000 steps; its T matches the quadrature of the energy integral to 1e-6
// (normal_hertz_test.cc), far below any tolerance a collision is measured to.
constexpr double kScaledStep = 2e-4;

struct State {
  double x, u;  // scaled overlap and its rate
};

double ScaledForce(const State& s, double c) {
  const double x = std::max(s.x, 0.0);
  return x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * s.u;
}

State Rate(const State& s, double c) { return {s.u, -ScaledForce(s, c)}; }

State Advance(const State& s, const State& k, double h) { return {s.x + h * k.x, s.u + h * k.u}; }

}  // namespace

HertzScaledContact HertzCutContact(double eta) {
  const double c = eta * std::sqrt(1.5);
  const double h = kScaledStep;
  State s{0.0, 1.0};
  double t = 0.0, x_max = 0.0;
  // The force is positive right after touch (the overlap rate is 1); the contact ends
  // where it first returns to zero, or the overlap does (elastic).
  for (int step = 0; step < 10'000'000; ++step) {
    const State k1 = Rate(s, c);
    const State k2 = Rate(Advance(s, k1, 0.5 * h), c);
    const State k3 = Rate(Advance(s, k2, 0.5 * h), c);
    const State k4 = Rate(Advance(s, k3, h), c);
    const State next{s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
                     s.u + h / 6.0 * (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u)};
    x_max = std::max(x_max, next.x);
    const double f0 = ScaledForce(s, c), f1 = ScaledForce(next, c);
    const bool separated = next.u < 0.0 && (f1 <= 0.0 || next.x <= 0.0);
    if (step > 0 && separated) {
      // Linear interpolation to the zero of the force (or of the overlap, whichever comes
      // first); the rate varies smoothly there.
      double w = 1.0;
      if (f1 <= 0.0 && f0 > 0.0) w = f0 / (f0 - f1);
      if (next.x <= 0.0 && s.x > 0.0) w = std::min(w, s.x / (s.x - next.x));
      return {std::abs(s.u + w * (next.u - s.u)), t + w * h, x_max};
    }
    s = next;
    t += h;
  }
  return {0.0, t, x_max};  // not reached for any finite eta (the overdamped force still ends)
}

double EdemHertzDamping(double e) {
  const double ln_e = std::log(e);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  return -2.0 * std::sqrt(5.0 / 6.0) * beta;
}

double CorrectedHertzDamping(double e) {
  if (e >= 1.0) return 0.0;
  // A handful of distinct CORs per scene: solve each once per process.
  static std::mutex mutex;
  static std::map<double, double> solved;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = solved.find(e); it != solved.end()) return it->second;
  }
  // e(eta) falls monotonically from 1; bracket, then bisect.
  double lo = 0.0, hi = 1.0;
  while (HertzCutContact(hi).restitution > e && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (HertzCutContact(mid).restitution > e ? lo : hi) = mid;
  }
  const double eta = 0.5 * (lo + hi);
  std::lock_guard<std::mutex> lock(mutex);
  solved[e] = eta;
  return eta;
}

double EffectiveYoungModulus(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / e_i + (1.0 - nu_j * nu_j) / e_j);
}

double EffectiveShearModulus(double e_i, double nu_i, double e_j, double nu_j) {
  return 1.0 / (2.0 * (2.0 - nu_i) * (1.0 + nu_i) / e_i + 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / e_j);
}

double HertzContactTime(double e_star, double r_star, double m_star, double v0, double scaled_duration) {
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_star);
  return scaled_duration * std::pow(m_star / k, 0.4) * std::pow(v0, -0.2);
}

EngineError HertzMindlinNormal::Prepare(PairCoefficients* out) const {
  const ContactPairParams& p = out->params;
  if (!(p.restitution > 0.0 && p.restitution <= 1.0)) {
    return EngineError::Invalid("restitution must be in (0, 1], got " + std::to_string(p.restitution));
  }
  if (!(p.effective_young_modulus > 0.0) || !std::isfinite(p.effective_young_modulus)) {
    return EngineError::Invalid("hertz_mindlin needs a Young's modulus > 0 for both materials (E* = " +
                                std::to_string(p.effective_young_modulus) + " Pa)");
  }
  out->hertz_damping =
      damping_ == HertzDamping::kCorrected ? CorrectedHertzDamping(p.restitution) : EdemHertzDamping(p.restitution);
  return EngineError::Ok();
}

NormalResult HertzMindlinNormal::Compute(const ContactGeometry& g, const PairCoefficients& c) const {
  NormalResult r;
  const double a = std::sqrt(g.r_eff * g.delta);  // the contact radius
  r.k_n = 2.0 * c.params.effective_young_modulus * a;
  r.gamma_n = c.hertz_damping * std::sqrt(r.k_n * g.m_eff);
  // -v_n is the overlap rate; a negative total would pull the bodies together: cut it.
  r.force = std::max(0.0, 2.0 / 3.0 * r.k_n * g.delta - r.gamma_n * g.v_n);
  return r;
}

}  // namespace sorter::engine
