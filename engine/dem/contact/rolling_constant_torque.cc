#include "engine/dem/contact/rolling_constant_torque.h"

#include <algorithm>

namespace sorter::engine {

Eigen::Vector3d ConstantTorqueRolling::Compute(const ContactGeometry& g, const PairCoefficients& c,
                                               const NormalResult& normal,
                                               const TangentialResult& /*tangential*/,
                                               ContactState* /*state*/) const {
  const double w = g.omega_rel.norm();
  if (w < rest_threshold_) return Eigen::Vector3d::Zero();
  const double full = c.params.rolling_friction * normal.force * g.r_eff;
  const double stop = g.inertia_eff * w / g.dt;  // brings omega_rel to zero this step
  return -(std::min(full, stop) / w) * g.omega_rel;
}

}  // namespace sorter::engine
