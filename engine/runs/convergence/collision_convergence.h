// The collision subject (convergence_config.h CollisionSubject): a head-on collision at a
// ladder of steps per contact time, the measured COR against the analytic e.
//
// Not smooth: the contact begins and ends between steps (the force switches on at the
// first step whose drift found an overlap), so the onset phase jumps from rung to rung and
// the error need not fall at the integrator's order 2; the half-step lag of the dashpot's
// velocity adds an O(dt / t_c) part. The table reports what it measures; its formal order
// is 1 (the switch-on error) and the summary says it is not smooth.
#pragma once

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

// One row per rung: quantity cor_sphere_sphere or cor_sphere_plate (unit 1).
EngineError RunCollisionConvergence(const CollisionSubject& subject, int timing_repeats, RunObserver& observer,
                                    ConvergenceResult* out);

}  // namespace sorter::engine::convergence
