// The convergence run kind (convergence.proto) as a worker job (worker/job_runner.cc
// dispatches here).
#pragma once

#include "engine/core/run_observer.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "scenario/run_config.h"
#include "storage/status.h"
#include "worker/job_runner.h"

namespace sorter::worker {

Status RunConvergenceJob(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                         v1::Results* results);

}  // namespace sorter::worker
