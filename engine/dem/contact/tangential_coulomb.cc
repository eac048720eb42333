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

TangentialResult CoulombSpringTangential::Compute(const ContactGeometry& g,
                                                  const PairCoefficients& c,
                                                  const NormalResult& normal,
                                                  ContactState* state) const {
  const ContactPairParams& p = c.params;
  TangentialResult r;
  r.k_t = normal.k_n * TangentialStiffnessRatio(p.poisson_ratio);
  const double gamma_t = p.tangential_damping_ratio > 0.0
                             ? p.tangential_damping_ratio * 2.0 * std::sqrt(g.m_eff * r.k_t)
                             : 0.0;
  Eigen::Vector3d xi = RotateIntoTangentPlane(state->xi, g.n);
  xi += g.v_t * g.dt;
  Eigen::Vector3d f = -r.k_t * xi - gamma_t * g.v_t;
  const double cap = p.sliding_friction * normal.force;
  const double f2 = f.squaredNorm();
  if (f2 > cap * cap) {
    f *= cap / std::sqrt(f2);
    r.sliding = true;
    xi = r.k_t > 0.0 ? Eigen::Vector3d(-(f + gamma_t * g.v_t) / r.k_t) : Eigen::Vector3d::Zero();
  }
  state->xi = xi;
  r.force = f;
  return r;
}

}  // namespace sorter::engine
