// Elastic-plastic spring-dashpot rolling resistance (Ai, Chen, Rotter & Ooi 2011, Powder
// Technol. 206, 269, "model C"), the stable alternative to the constant torque.
//
//   omega_roll = omega_rel - (omega_rel . n) n           rolling part (twist excluded)
//   M_k       <- rotate M_k into the tangent plane, then M_k -= k_r omega_roll dt
//   |M_k|     <= M_m = mu_r |F_n| R_r                    plastic limit: scale back to M_m
//   M_d        = -eta_r 2 sqrt(I_r k_r) omega_roll       only while elastic (|M_k| < M_m),
//                                                        the paper's f = 0 at full mobilisation
//   T_r        = M_k + M_d
//
// k_r: by default k_t R_r^2 (Iwashita & Oda 1998, the stiffness Ai et al. use for model C);
// optionally the paper's alternative 2.25 k_n mu_r^2 R_r^2 (Jiang et al. 2005). I_r is the
// moment of inertia of the relative rolling mode about the contact point (ContactGeometry::
// inertia_contact). Unlike the constant torque, the spring brings omega_roll to rest by a
// damped oscillation and holds a static torque, so it does not chatter.
#pragma once

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

enum class RollingStiffnessRule {
  kTangentialTimesR2,  // k_r = k_t R_r^2 (default)
  kAi2011,             // k_r = 2.25 k_n mu_r^2 R_r^2
};

class ElasticPlasticRolling final : public RollingModel {
 public:
  explicit ElasticPlasticRolling(RollingStiffnessRule rule = RollingStiffnessRule::kTangentialTimesR2)
      : rule_(rule) {}
  std::string_view name() const override { return "elastic_plastic"; }
  Eigen::Vector3d Compute(const ContactGeometry& g, const PairCoefficients& c,
                          const NormalResult& normal, const TangentialResult& tangential,
                          ContactState* state) const override;

 private:
  RollingStiffnessRule rule_;
};

}  // namespace sorter::engine
