#include "engine/sorting/run/jet_drag_forcing.h"


#include "engine/fluid/drag_law.h"
#include "engine/fluid/drag_relaxation.h"

namespace sorter::engine::sorting {

JetDragForcing::JetDragForcing(const SortingShapes& shapes, fluid::AirProperties air, DragAreaKind area)
    : shapes_(shapes),
      air_(air),
      area_(area == DragAreaKind::kProjection ? fluid::DragAreaReference::kProjection
                                              : fluid::DragAreaReference::kEquivalentSphere) {}

void JetDragForcing::SetValves(const ValveBank* valves, bool permanently_open) {
  valves_ = valves;
  permanently_open_ = permanently_open;
}

void JetDragForcing::Apply(double time, double dt, dem::DemState* state) {
  if (bar_ == nullptr) return;
  // The air acts over the step that ends at time + dt; the valves are read at its end.
  const double t = time + dt;
  const int nozzles = bar_->config().nozzle_count;
  if (permanently_open_) {
    fraction_.assign(nozzles, 1.0);
  } else {
    if (valves_ == nullptr || !valves_->AnyOpen(t)) return;
    valves_->Fractions(t, &fraction_);
  }
  const geometry::Aabb bounds = bar_->CouplingBounds();
  for (size_t c = 0; c < state->size(); ++c) {
    const Eigen::Vector3d& p = state->position[c];
    if (!bounds.Contains(p)) continue;
    Eigen::Vector3d u;
    if (!bar_->AirVelocity(p, fraction_.data(), &u)) continue;
    Eigen::Vector3d& v = state->velocity[c];
    const Eigen::Vector3d rel = u - v;
    const double speed = rel.norm();
    if (!(speed > 0.0)) continue;
    const int shape = state->shape[c];
    const ShapeData& drag = shapes_.drag[shape];
    const Eigen::Vector3d rel_body = state->orientation[c].conjugate() * rel;
    const fluid::DragShape body{shapes_.mass_of_shape[shape], drag.equivalent_diameter(), drag.sphericity()};
    const fluid::DragRate rate = fluid::ComputeDragRate(body, drag.ProjectionArea(rel_body),
                                                        drag.CrosswiseSphericity(rel_body), rel, air_, 1.0, area_);
    const double k = rate.k_per_s;
    v = fluid::RelaxVelocity(v, u, k, dt);
    ++coupled_;
  }
}

}  // namespace sorter::engine::sorting
