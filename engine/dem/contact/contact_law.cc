#include "engine/dem/contact/contact_law.h"

#include <cassert>
#include <string>

namespace sorter::engine {

EngineError ContactLaw::Prepare(const ContactPairParams& params, PairCoefficients* out) const {
  assert(valid());
  const ContactPairParams& p = params;
  if (!(p.sliding_friction >= 0.0)) {
    return EngineError::Invalid("sliding_friction must be >= 0, got " + std::to_string(p.sliding_friction));
  }
  if (!(p.rolling_friction >= 0.0)) {
    return EngineError::Invalid("rolling_friction must be >= 0, got " + std::to_string(p.rolling_friction));
  }
  if (!(p.poisson_ratio >= 0.0 && p.poisson_ratio < 1.0)) {
    return EngineError::Invalid("poisson_ratio must be in [0, 1), got " + std::to_string(p.poisson_ratio));
  }
  if (!(p.tangential_damping_ratio >= 0.0) || !(p.rolling_damping_ratio >= 0.0)) {
    return EngineError::Invalid("damping ratios must be >= 0");
  }
  *out = PairCoefficients{};
  out->params = params;
  return normal_->Prepare(out);
}

ContactForces ContactLaw::Compute(const ContactGeometry& g, const PairCoefficients& c,
                                  ContactState* state) const {
  ContactForces f;
  f.normal = normal_->Compute(g, c);
  f.tangential = tangential_->Compute(g, c, f.normal, state);
  f.rolling_torque = rolling_->Compute(g, c, f.normal, f.tangential, state);
  const Eigen::Vector3d force = f.normal.force * g.n + f.tangential.force;
  f.force_i = force;
  f.torque_i = g.lever_i.cross(force) + f.rolling_torque;
  f.force_j = -force;
  f.torque_j = g.wall ? Eigen::Vector3d::Zero()
                      : Eigen::Vector3d(g.lever_j.cross(-force) - f.rolling_torque);
  return f;
}

std::optional<ContactForces> ContactLaw::ComputeSphereSphere(const ContactSide& i,
                                                             const ContactSide& j, double dt,
                                                             const PairCoefficients& c,
                                                             ContactState* state) const {
  const std::optional<ContactGeometry> g = SphereSphereGeometry(i, j, dt);
  if (!g) return std::nullopt;
  return Compute(*g, c, state);
}

std::optional<ContactForces> ContactLaw::ComputeSphereWall(const ContactSide& i,
                                                           const ContactWall& wall, double dt,
                                                           const PairCoefficients& c,
                                                           ContactState* state) const {
  const std::optional<ContactGeometry> g = SphereWallGeometry(i, wall, dt);
  if (!g) return std::nullopt;
  return Compute(*g, c, state);
}

}  // namespace sorter::engine
