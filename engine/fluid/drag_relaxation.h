// Integrating drag so that it stays stable for light particles in fast air (PHYSICS.md §4):
// over one step the relaxation rate k (drag_law.h) is frozen and dv/dt = -k (v - u_f) is
// solved exactly,
//
//   v(t + dt) = u_f + (v - u_f) exp(-k dt).
//
// For a frozen k this is the exact solution, so it is unconditionally stable: whatever
// k dt (a 0.1 mm grain in a 300 m/s jet has 1/k far below the DEM step), v moves toward
// u_f by the fraction 1 - exp(-k dt) in (0, 1] and never passes it, in each component and
// in floating point (u_f + (v - u_f) e keeps the sign of v - u_f). Explicit Euler, by
// contrast, overshoots u_f once k dt > 1 and diverges once k dt > 2. The only error is
// k's dependence on |u_rel| within the step, first order in dt and bounded because the
// update is a contraction toward u_f.
//
// With another constant acceleration g beside drag (gravity, a contact force held over
// the step), dv/dt = -k (v - u_f) + g has the exact solution
//
//   v(t + dt) = v + (u_f - v)(1 - e) + g (1 - e)/k,    e = exp(-k dt),
//
// with (1 - e)/k -> dt as k -> 0; its fixed point u_f + g/k is the exact terminal velocity
// for any dt, where splitting the two (relax, then add g dt) settles at u_f + g dt/(1 - e).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "engine/fluid/drag_law.h"

namespace sorter::engine::fluid {

// REQUIRES: k_per_s >= 0, dt >= 0.
inline Eigen::Vector3d RelaxVelocity(const Eigen::Vector3d& v, const Eigen::Vector3d& u_f, double k_per_s, double dt) {
  return u_f + (v - u_f) * std::exp(-k_per_s * dt);
}

// The exact solution with a constant extra acceleration (m/s^2). REQUIRES: k_per_s >= 0, dt >= 0.
Eigen::Vector3d RelaxVelocityWithAcceleration(const Eigen::Vector3d& v, const Eigen::Vector3d& u_f, double k_per_s,
                                              const Eigen::Vector3d& acceleration, double dt);

struct DragStepResult {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, after the step
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // N, m (v_new - v)/dt: the mean drag over the step
  DragRate rate;                                       // k and its ingredients, at the step's start
};

// One drag step: k from the relative velocity at the start of the step, then RelaxVelocity.
// a_perp, phi_perp: for the current direction of u_f - v in the clump's frame.
// REQUIRES: dt > 0 and ComputeDragRate's requirements.
DragStepResult DragStep(const DragShape& shape, double a_perp, double phi_perp, const Eigen::Vector3d& v,
                        const Eigen::Vector3d& u_f, double dt, const AirProperties& air, double porosity = 1.0,
                        DragAreaReference area_reference = DragAreaReference::kProjection);

}  // namespace sorter::engine::fluid
