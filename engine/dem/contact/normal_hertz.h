// Hertz normal force with the damping of the Hertz-Mindlin (no-slip) model as EDEM and
// LIGGGHTS document it (after Tsuji, Tanaka & Ishida 1992), repulsive only:
//
//     S_n = 2 E* sqrt(R* delta)                       (the contact's normal stiffness dF/ddelta)
//     F_n = max(0, 4/3 E* sqrt(R*) delta^(3/2) - eta sqrt(S_n m*) v_n)
//
//     1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   R* = r_i r_j/(r_i + r_j),   m* as always
//     (a wall: R* = r_i, m* = m_i, E* with the wall material's E and nu).
//
// The damping constant eta (dimensionless) maps the pair's COR e. Two conventions:
//
//  "edem": eta = -2 sqrt(5/6) beta,  beta = ln e / sqrt(ln^2 e + pi^2)  (EDEM's manual,
//    LIGGGHTS pair gran model hertz). With the cut at zero force this contact's real COR
//    is higher than e (0.1 -> 0.253, 0.3 -> 0.397, 0.5 -> 0.550, 0.7 -> 0.718, 0.9 -> 0.902;
//    HertzCutContact below gives the exact value, collision_test.cc prints the table). Kept for users who reproduce an EDEM
//    or LIGGGHTS setup.
//
//  "corrected" (DEFAULT): eta solved so that the cut contact has exactly COR e, as the
//    linear law's corrected convention does (normal_linear.h). The COR asked for is the
//    COR obtained.
//
// Why one eta serves every pair and every speed. With overlap x = delta/delta*, time
// s = t/tau, tau = (m*/k)^(2/5) v0^(-1/5), delta* = v0 tau and k = 4/3 E* sqrt(R*), the
// equation of the contact becomes
//
//     x'' = -x^(3/2) - eta sqrt(3/2) x^(1/4) x',   x(0) = 0, x'(0) = 1,
//
// free of every material and of v0. So the COR depends on eta alone (Tsuji's point: a
// damping proportional to delta^(1/4) gives a COR independent of the impact speed), and the
// contact time is T(eta) tau, i.e. proportional to v0^(-1/5). The elastic case (eta = 0)
// has T = 3.2181 and x_max = (5/4)^(2/5): t_c = 2.868 (m*^2/(R* E*^2 v0))^(1/5), Hertz's
// result.
#pragma once

#include <string_view>

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

enum class HertzDamping { kCorrected, kEdem };

// The dimensionless cut contact for damping constant eta (the equation above, integrated
// once with RK4 at 1e-4 of the scaled time, the end found by interpolation of the force).
struct HertzScaledContact {
  double restitution = 0.0;  // e = |x'| at the end [-]
  double duration = 0.0;     // T, scaled time from touch until the force returns to zero
  double max_overlap = 0.0;  // x_max, scaled
};
HertzScaledContact HertzCutContact(double eta);

// EDEM's and LIGGGHTS's eta for COR e. REQUIRES: 0 < e <= 1.
double EdemHertzDamping(double e);
// eta such that HertzCutContact(eta).restitution == e (to ~1e-9). REQUIRES: 0 < e <= 1.
double CorrectedHertzDamping(double e);

// Effective moduli of a pair of materials (E [Pa], nu [-]).
double EffectiveYoungModulus(double e_i, double nu_i, double e_j, double nu_j);
// 1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j (Mindlin).
double EffectiveShearModulus(double e_i, double nu_i, double e_j, double nu_j);

// s, duration of a head-on contact of effective mass m* [kg] and radius R* [m] at impact
// speed v0 [m/s], from the scaled duration T = HertzCutContact(eta).duration (callers that
// check many pairs of one material pair compute T once). REQUIRES: all > 0.
double HertzContactTime(double e_star, double r_star, double m_star, double v0, double scaled_duration);

class HertzMindlinNormal final : public NormalModel {
 public:
  explicit HertzMindlinNormal(HertzDamping damping) : damping_(damping) {}
  std::string_view name() const override { return "hertz_mindlin"; }
  HertzDamping damping() const { return damping_; }
  EngineError Prepare(PairCoefficients* out) const override;
  NormalResult Compute(const ContactGeometry& g, const PairCoefficients& c) const override;

 private:
  HertzDamping damping_;
};

}  // namespace sorter::engine
