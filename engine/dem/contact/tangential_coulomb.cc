#include "engine/dem/contact/tangential_coulomb.h"

#include <cmath>

#include "engine/dem/contact/linear_coulomb_law.h"

namespace sorter::engine {

namespace {

using Lanes = contact_law::ScalarLanes;
using Vec3 = contact_law::Vec3<Lanes>;

Vec3 Components(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

// xi parallel to n has no tangent direction to keep: the history is lost (cannot happen for
// small rotations per step, which is what a stable step gives).
Eigen::Vector3d RotateIntoTangentPlane(const Eigen::Vector3d& xi, const Eigen::Vector3d& n) {
  const Vec3 r = contact_law::RotateSpring<Lanes>(Components(xi), Components(n));
  return {r.x, r.y, r.z};
}

TangentialResult CoulombSpringStep(const ContactGeometry& g, double k_t, double gamma_t, double cap,
                                   ContactState* state) {
  TangentialResult r;
  r.k_t = k_t;
  Vec3 spring = contact_law::RotateSpring<Lanes>(Components(state->xi), Components(g.n));
  Vec3 f;
  r.sliding = contact_law::CoulombSpring<Lanes>(k_t, gamma_t, cap, Components(g.v_t), g.dt, &spring, &f);
  state->xi = Eigen::Vector3d(spring.x, spring.y, spring.z);
  r.force = Eigen::Vector3d(f.x, f.y, f.z);
  return r;
}

TangentialResult CoulombSpringTangential::Compute(const ContactGeometry& g,
                                                  const PairCoefficients& c,
                                                  const NormalResult& normal,
                                                  ContactState* state) const {
  const ContactPairParams& p = c.params;
  const double k_t = normal.k_n * TangentialStiffnessRatio(p.poisson_ratio);
  const double gamma_t = contact_law::LinearTangentialDamping(p.tangential_damping_ratio, g.m_eff, k_t);
  return CoulombSpringStep(g, k_t, gamma_t, p.sliding_friction * normal.force, state);
}

TangentialResult MindlinNoSlipTangential::Compute(const ContactGeometry& g, const PairCoefficients& c,
                                                  const NormalResult& normal, ContactState* state) const {
  const double k_t = 8.0 * c.params.effective_shear_modulus * std::sqrt(g.r_eff * g.delta);
  const double gamma_t = c.hertz_damping * std::sqrt(k_t * g.m_eff);
  return CoulombSpringStep(g, k_t, gamma_t, c.params.sliding_friction * normal.force, state);
}

}  // namespace sorter::engine
