// The seed's rolling resistance: a constant directional torque (EDEM's "type A")
//
//     T_r = -mu_r |F_n| R_r omega_rel / |omega_rel|,    R_r = R* (r_i for a wall).
//
// Taken literally it chatters: near omega_rel = 0 the full torque flips omega_rel every
// step and pumps energy. Stabilised here (PHYSICS.md §3):
//   * the magnitude is capped at inertia_eff |omega_rel| / dt, the torque that brings
//     omega_rel to exactly zero in this step (the equal-and-opposite pair changes
//     omega_rel at T / inertia_eff), so this torque alone can stop but never reverse it;
//   * below `rest_threshold` the torque is zero, so a particle at rest stays at rest.
// omega_rel is the full relative angular velocity (twist included), as in the seed.
#pragma once

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

class ConstantTorqueRolling final : public RollingModel {
 public:
  // rest_threshold: rad/s below which omega_rel counts as zero; default 1e-9 rad/s (far
  // below any rotation that matters for a trajectory, far above round-off of omega).
  explicit ConstantTorqueRolling(double rest_threshold = 1e-9) : rest_threshold_(rest_threshold) {}
  std::string_view name() const override { return "constant_torque"; }
  Eigen::Vector3d Compute(const ContactGeometry& g, const PairCoefficients& c,
                          const NormalResult& normal, const TangentialResult& tangential,
                          ContactState* state) const override;

 private:
  double rest_threshold_;
};

}  // namespace sorter::engine
