// Time integration of rigid clumps (PHYSICS.md §3, "Integration"): velocity Verlet for
// translation and, for rotation, Euler's equations in the body's principal frame
//
//     J w' + w x (J w) = T_body,      T_body = q^-1 T_world q,
//
// with the orientation as a unit quaternion q (body -> world). One step is split as
//
//   KickHalf   v += a dt/2;      w += w' dt/2  (torque at the start of the step)
//   Drift      x += v dt;        q <- q (x) exp(w dt / 2), then normalised
//   [forces and torques at the new positions]
//   KickHalf   v += a dt/2;      w += w' dt/2  (torque at the end of the step)
//
// so that the contact forces are computed once per step, between the drifts, as in any
// velocity-Verlet DEM. The rotation of the drift is exact for a constant body rate; the
// gyroscopic term w x (J w) is taken implicitly in each half kick (a few fixed-point
// iterations of the midpoint rule), which keeps a free top's energy and angular momentum
// from drifting the way an explicit evaluation does.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sorter::engine::dem {

struct RigidBodyInertia {
  double mass = 0.0;                                     // kg
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // kg m^2, body frame
};

struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // m, centre of mass, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // m/s, world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();   // rad/s, body frame
};

// Half kick with force (world) and torque (world) acting on the body.
void KickHalf(const RigidBodyInertia& inertia, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt,
              RigidBodyState* state);
void Drift(double dt, RigidBodyState* state);

Eigen::Vector3d WorldAngularVelocity(const RigidBodyState& state);
Eigen::Vector3d WorldAngularMomentum(const RigidBodyInertia& inertia, const RigidBodyState& state);
double KineticEnergy(const RigidBodyInertia& inertia, const RigidBodyState& state);

}  // namespace sorter::engine::dem
