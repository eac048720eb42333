// One contact law: a normal, a tangential and a rolling sub-model, called in that fixed
// order on geometry computed once (STYLE.md 6; LAMMPS GranularModel::calculate_forces).
//
//   geometry -> normal (|F_n|, k_n) -> tangential (F_t, k_t, uses |F_n|) ->
//   rolling (T_r, uses |F_n| and k_t) -> forces and torques on i and j
//
// Force on i: F = |F_n| n + F_t applied at the contact point; torque on i:
// lever_i x F + T_r. j receives -F and lever_j x (-F) - T_r, so linear and angular
// momentum are conserved exactly (about any point, since both act at the same point).
#pragma once

#include <memory>
#include <optional>

#include "engine/dem/contact/contact_submodel.h"

namespace sorter::engine {

struct ContactForces {
  Eigen::Vector3d force_i = Eigen::Vector3d::Zero();   // N, on i's body
  Eigen::Vector3d torque_i = Eigen::Vector3d::Zero();  // N m, about i's com
  Eigen::Vector3d force_j = Eigen::Vector3d::Zero();   // N, on j (the wall's reaction for a wall)
  Eigen::Vector3d torque_j = Eigen::Vector3d::Zero();  // N m, about j's com (zero for a wall)
  NormalResult normal;
  TangentialResult tangential;
  Eigen::Vector3d rolling_torque = Eigen::Vector3d::Zero();  // N m, T_r on i
};

class ContactLaw {
 public:
  ContactLaw() = default;
  ContactLaw(std::unique_ptr<NormalModel> normal, std::unique_ptr<TangentialModel> tangential,
             std::unique_ptr<RollingModel> rolling)
      : normal_(std::move(normal)), tangential_(std::move(tangential)), rolling_(std::move(rolling)) {}

  bool valid() const { return normal_ && tangential_ && rolling_; }
  const NormalModel& normal() const { return *normal_; }
  const TangentialModel& tangential() const { return *tangential_; }
  const RollingModel& rolling() const { return *rolling_; }

  // Derives the per-pair constants once (e.g. the corrected damping); error names the
  // offending parameter.
  EngineError Prepare(const ContactPairParams& params, PairCoefficients* out) const;

  // Forces for a contact whose geometry is known. Updates the history in *state.
  ContactForces Compute(const ContactGeometry& g, const PairCoefficients& c,
                        ContactState* state) const;

  // Geometry and forces in one call; nullopt when the bodies do not overlap (the caller
  // then drops the contact and its history).
  std::optional<ContactForces> ComputeSphereSphere(const ContactSide& i, const ContactSide& j,
                                                   double dt, const PairCoefficients& c,
                                                   ContactState* state) const;
  std::optional<ContactForces> ComputeSphereWall(const ContactSide& i, const ContactWall& wall,
                                                 double dt, const PairCoefficients& c,
                                                 ContactState* state) const;

 private:
  std::unique_ptr<NormalModel> normal_;
  std::unique_ptr<TangentialModel> tangential_;
  std::unique_ptr<RollingModel> rolling_;
};

}  // namespace sorter::engine
