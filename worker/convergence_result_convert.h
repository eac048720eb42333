// engine::convergence::ConvergenceResult -> sorter.v1.ConvergenceResult (field for field).
#pragma once

#include "engine/runs/convergence/convergence_types.h"
#include "sorter/v1/convergence.pb.h"

namespace sorter::worker {

v1::ConvergenceResult ToConvergenceResult(const engine::convergence::ConvergenceResult& result);

}  // namespace sorter::worker
