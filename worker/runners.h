// The worker's runner of each run kind: the runner column of the run-kind table
// (scenario/run_kinds.h), kept here because runners link the engine and the server must
// not. Keyed by the kind's row; tests/worker/runners_test.cc checks that every row that
// compiles to a run has its runner.
#pragma once

#include "engine/core/run_observer.h"
#include "scenario/run_config.h"
#include "scenario/run_kinds.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"
#include "worker/job_runner.h"

namespace sorter::worker {

// Runs a compiled config (it may be moved from) of the scenario it was compiled from.
using Runner = Status (*)(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request,
                          engine::RunObserver& observer, v1::Results* results);

// The runner of `kind`, or null when the kind runs no job of its own (a sweep).
Runner FindRunner(const scenario::RunKind& kind);

}  // namespace sorter::worker
