// The sorting subject (convergence_config.h SortingSubject): one short sorting run at each
// DEM step; TNR, TPR and the mean belt-edge velocity against the finest step's run.
//
// Not smooth, and not only discretisation: a rate counts particles, and a smaller step
// moves every contact (and so every particle) a little, which reshuffles the fates. The
// rows carry the rate's Wilson 95 % interval beside its error: a discretisation error
// inside the interval is below what the run's counting can resolve. The fitted order is
// reported, but no order is expected (formal order NaN).
#pragma once

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

EngineError RunSortingConvergence(const SortingSubject& subject, RunObserver& observer, ConvergenceResult* out);

}  // namespace sorter::engine::convergence
