// The ejection subject (convergence_config.h EjectionSubject): one clump through an open
// jet in the 3D engine at a ladder of DEM steps.
//
// Formal order: the world's velocity Verlet is second order, and exact for the constant
// gravity alone; the jet drag is a separate stage after the full step (dem_world.h
// kForcing), an exact relaxation with the rate and the air velocity frozen at the step's
// end (jet_drag_forcing.h). That splitting is first order (Lie), and so is switching the
// drag on at the first step that ends inside the jet's coupling region; the end point
// converges at order 1. Measured: 1.15-1.34 (scenarios/convergence_ejection.json); with
// the jet out of reach every rung matches the reference to 1e-13 (Verlet is exact for
// gravity), so the first order is the drag stage's.
#pragma once

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

inline constexpr double kEjectionFormalOrder = 1.0;

// Rows x_end, z_end (m), vx_end, vz_end (m/s) per rung, plus orders. InvalidConfig naming
// the field for a bad material, template or ladder.
EngineError RunEjectionConvergence(const EjectionSubject& subject, int timing_repeats, RunObserver& observer,
                                   ConvergenceResult* out);

}  // namespace sorter::engine::convergence
