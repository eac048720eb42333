#include "engine/dem/contact/tangential_coulomb.h"

#include <cmath>

namespace sorter::engine {

Eigen::Vector3d RotateIntoTangentPlane(const Eigen::Vector3d& xi, const Eigen::Vector3d& n) {
  const double len2 = xi.squaredNorm();
  if (len2 == 0.0) return xi;
  const Eigen::Vector3d proj = xi - xi.dot(n) * n;
  const double proj2 = proj.squaredNorm();
  // xi parallel to n has no tangent direction to keep: the history is lost (cannot happen
  // for small rotations per step, which is what a stable step gives).
  if (proj2 == 0.0) return Eigen::Vector3d::Zero();
  return proj * std::sqrt(len2 / proj2);
}

TangentialResult CoulombSpringStep(const ContactGeometry& g, double k_t, double gamma_t, double cap,
                                   ContactState* state) {
  TangentialResult r;
  r.k_t = k_t;
  Eigen::Vector3d xi = RotateIntoTangentPlane(state->xi, g.n);
  xi += g.v_t * g.dt;
  Eigen::Vector3d f = -k_t * xi - gamma_t * g.v_t;
  const double f2 = f.squaredNorm();
  if (f2 > cap * cap) {
    f *= cap / std::sqrt(f2);
    r.sliding = true;
    xi = k_t > 0.0 ? Eigen::Vector3d(-(f + gamma_t * g.v_t) / k_t) : Eigen::Vector3d::Zero();
  }
  state->xi = xi;
  r.force = f;
  return r;
}

TangentialResult CoulombSpringTangential::Compute(const ContactGeometry& g,
                                                  const PairCoefficients& c,
                                                  const NormalResult& normal,
                                                  ContactState* state) const {
  const ContactPairParams& p = c.params;
  const double k_t = normal.k_n * TangentialStiffnessRatio(p.poisson_ratio);
  const double gamma_t =
      p.tangential_damping_ratio > 0.0 ? p.tangential_damping_ratio * 2.0 * std::sqrt(g.m_eff * k_t) : 0.0;
  return CoulombSpringStep(g, k_t, gamma_t, p.sliding_friction * normal.force, state);
}

TangentialResult MindlinNoSlipTangential::Compute(const ContactGeometry& g, const PairCoefficients& c,
                                                  const NormalResult& normal, ContactState* state) const {
  const double k_t = 8.0 * c.params.effective_shear_modulus * std::sqrt(g.r_eff * g.delta);
  const double gamma_t = c.hertz_damping * std::sqrt(k_t * g.m_eff);
  return CoulombSpringStep(g, k_t, gamma_t, c.params.sliding_friction * normal.force, state);
}

}  // namespace sorter::engine
