#include "engine/dem/contact/rolling_elastic_plastic.h"

#include <cmath>

#include "engine/dem/contact/tangential_coulomb.h"

namespace sorter::engine {

Eigen::Vector3d ElasticPlasticRolling::Compute(const ContactGeometry& g, const PairCoefficients& c,
                                               const NormalResult& normal,
                                               const TangentialResult& tangential,
                                               ContactState* state) const {
  const double mu_r = c.params.rolling_friction;
  const double r = g.r_eff;
  const double k_r = rule_ == RollingStiffnessRule::kAi2011 ? 2.25 * normal.k_n * mu_r * mu_r * r * r
                                                            : tangential.k_t * r * r;
  const Eigen::Vector3d omega_roll = g.omega_rel - g.omega_rel.dot(g.n) * g.n;
  // The spring torque turns with the contact, like the tangential history.
  Eigen::Vector3d m_k = RotateIntoTangentPlane(state->rolling_torque, g.n);
  m_k -= k_r * g.dt * omega_roll;
  state->rolling_angle += omega_roll.norm() * g.dt;
  const double m_max = mu_r * normal.force * r;
  const double mk = m_k.norm();
  bool plastic = false;
  if (mk >= m_max) {
    m_k = mk > 0.0 ? Eigen::Vector3d(m_k * (m_max / mk)) : Eigen::Vector3d::Zero();
    plastic = true;
  }
  state->rolling_torque = m_k;
  if (plastic) return m_k;
  const double c_r = c.params.rolling_damping_ratio * 2.0 * std::sqrt(g.inertia_contact * k_r);
  return m_k - c_r * omega_roll;
}

}  // namespace sorter::engine
