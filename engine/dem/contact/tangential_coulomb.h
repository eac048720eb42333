// Tangential force: linear spring on the accumulated tangential displacement xi, capped by
// Coulomb friction with xi truncated at the cap (Cundall & Strack 1979; seed Eq. 4,
// PHYSICS.md §3). Per step:
//
//   1. rotate xi into the current tangent plane: drop its normal part and rescale to its
//      old length. The history is a displacement of the contact, which turns with the
//      contact; without the rescale a rotating contact would slowly lose (or, after
//      projection of a large normal part, abruptly lose) stored elastic energy;
//   2. xi += v_t dt;
//   3. F_t = -k_t xi - gamma_t v_t,   k_t = k_n 2(1-nu)/(2-nu),
//      gamma_t = eta_t 2 sqrt(m* k_t) (eta_t = 0 by default: off);
//   4. if |F_t| > mu |F_n|: scale F_t to mu |F_n| and set xi = -(F_t + gamma_t v_t)/k_t,
//      so the spring holds exactly the capped force and sliding stores no extra energy.
//
// Mindlin's no-slip tangential force of the Hertz-Mindlin model (EDEM, LIGGGHTS) is the same
// step with a stiffness that grows with the contact radius and the normal model's damping:
//
//   k_t = S_t = 8 G* sqrt(R* delta),   gamma_t = eta sqrt(S_t m*)     (normal_hertz.h)
//
// For like materials S_t / S_n = 2(1-nu)/(2-nu), the ratio the linear law uses.
#pragma once

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

// k_t / k_n for Poisson ratio nu (Mindlin's ratio for like materials).
inline double TangentialStiffnessRatio(double nu) { return 2.0 * (1.0 - nu) / (2.0 - nu); }

// Rotates xi into the plane normal to unit n, keeping |xi|.
Eigen::Vector3d RotateIntoTangentPlane(const Eigen::Vector3d& xi, const Eigen::Vector3d& n);

// Steps 1, 2, 3 and 4 for given k_t [N/m], gamma_t [N s/m] and cap mu |F_n| [N]: the one
// copy of the history update every tangential model shares.
TangentialResult CoulombSpringStep(const ContactGeometry& g, double k_t, double gamma_t, double cap,
                                   ContactState* state);

class CoulombSpringTangential final : public TangentialModel {
 public:
  std::string_view name() const override { return "coulomb_spring"; }
  TangentialResult Compute(const ContactGeometry& g, const PairCoefficients& c,
                           const NormalResult& normal, ContactState* state) const override;
};

// REQUIRES the hertz_mindlin normal model (its Prepare derives eta; MakeContactLaw refuses
// other pairings).
class MindlinNoSlipTangential final : public TangentialModel {
 public:
  std::string_view name() const override { return "mindlin_no_slip"; }
  TangentialResult Compute(const ContactGeometry& g, const PairCoefficients& c,
                           const NormalResult& normal, ContactState* state) const override;
};

}  // namespace sorter::engine
