// The flight_2d subject (convergence_config.h Flight2DSubject): the adjustment study's
// work-precision table of the 2D flight integrators, as convergence rows.
//
// Reuse, not a copy: the rows come from RunWorkPrecision (engine/adjust/adjustment_study.h)
// on a one-row adjustment table that holds the initial arrangement (zero deltas) and the
// subject's pulse, so no optimiser runs. Quantity end_point: the largest distance of the
// representative particles' crossing points from the reference's (value is NaN: the
// quantity is a distance). Smooth: the flight's events are located by bisection, so the
// integrators keep their formal orders (Euler 1, Heun 2, RK4 4, Dormand-Prince 5 in steps).
#pragma once

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

EngineError RunFlight2DConvergence(const Flight2DSubject& subject, RunObserver& observer, ConvergenceResult* out);

}  // namespace sorter::engine::convergence
