#include "engine/fluid/drag_relaxation.h"

#include <cassert>

namespace sorter::engine::fluid {

Eigen::Vector3d RelaxVelocityWithAcceleration(const Eigen::Vector3d& v, const Eigen::Vector3d& u_f, double k_per_s,
                                              const Eigen::Vector3d& acceleration, double dt) {
  assert(k_per_s >= 0.0 && dt >= 0.0);
  const double kdt = k_per_s * dt;
  const double fraction = -std::expm1(-kdt);  // 1 - e, accurate for small k dt
  // (1 - e)/k, written so that it tends to dt as k -> 0.
  const double effective_time = kdt > 0.0 ? fraction / k_per_s : dt;
  return v + (u_f - v) * fraction + acceleration * effective_time;
}

DragStepResult DragStep(const DragShape& shape, double a_perp, double phi_perp, const Eigen::Vector3d& v,
                        const Eigen::Vector3d& u_f, double dt, const AirProperties& air, double porosity,
                        DragAreaReference area_reference) {
  assert(dt > 0.0);
  DragStepResult r;
  r.rate = ComputeDragRate(shape, a_perp, phi_perp, u_f - v, air, porosity, area_reference);
  r.velocity = RelaxVelocity(v, u_f, r.rate.k_per_s, dt);
  r.force = shape.mass * (r.velocity - v) / dt;
  return r;
}

}  // namespace sorter::engine::fluid
