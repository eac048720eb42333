// The air drag of the nozzle jets on the particles in free flight (PHYSICS.md §4), as the
// DEM world's forcing stage.
//
// Per step: nothing at all unless a valve is open (or the bar is permanently open); then
// only clumps inside the bar's coupling box are looked at, and only those inside an open
// nozzle's coupling region feel air. Drag at the centroid, no fluid torque:
//
//   F = 1/2 rho_f |u_rel| c_D A eps^(1 - chi) u_rel,   u_rel = u_f - v,
//
// with Hölzer–Sommerfeld c_D (phi, phi_perp(u_rel)), Di Felice chi, A = A_perp(u_rel) (the
// seed) or the volume-equivalent sphere's cross-section. u_rel is turned into the clump's
// body frame to look up A_perp and phi_perp. eps = 1 (one-way coupling, no porosity field).
//
// Integration: the drag rate k = |F| / (m |u_rel|) is frozen over the step and the
// velocity relaxes exactly, v <- u_f + (v - u_f) exp(-k dt): unconditionally stable and
// never past u_f, however light the particle and fast the air.
#pragma once

#include <vector>

#include "engine/dem/world/dem_world.h"
#include "engine/fluid/drag_law.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "engine/sorting/valves/valve_bank.h"

namespace sorter::engine::sorting {

class JetDragForcing : public dem::ClumpForcing {
 public:
  JetDragForcing(const SortingShapes& shapes, fluid::AirProperties air, DragAreaKind area);

  // The bar and valves in use (the arrangement may change after the warm-up); not owned.
  void SetBar(const fluid::NozzleBar* bar) { bar_ = bar; }
  void SetValves(const ValveBank* valves, bool permanently_open);

  void Apply(double time, double dt, dem::DemState* state) override;
  // The relaxation never carries a clump past the air, so the fastest air bounds it.
  double MaxSpeed() const override { return bar_ != nullptr ? bar_->field().MaxSpeed() : 0.0; }

  long long coupled_clump_steps() const { return coupled_; }
  // Checkpoints: the counter is the forcing's only state (bar and valves are set again).
  void set_coupled_clump_steps(long long n) { coupled_ = n; }

 private:
  const SortingShapes& shapes_;
  fluid::AirProperties air_;
  fluid::DragAreaReference area_;
  const fluid::NozzleBar* bar_ = nullptr;
  const ValveBank* valves_ = nullptr;
  bool permanently_open_ = false;
  std::vector<double> fraction_;
  long long coupled_ = 0;
};

}  // namespace sorter::engine::sorting
