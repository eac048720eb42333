// The convergence run kind (issue 5): one subject at a ladder of steps, a work-precision
// table with observed orders. Dispatches to the subject's runner.
#pragma once

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

EngineError RunConvergence(const ConvergenceConfig& config, RunObserver& observer, ConvergenceResult* out);

}  // namespace sorter::engine::convergence
