// What every run kind's job does the same way: engine errors to statuses, provenance,
// and the result file with the effective scenario (worker/job_runner.cc dispatches to
// run_adjustment.cc, run_transport.cc, run_scene.cc, run_sorting.cc).
#pragma once

#include <string>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/fluid/twin_jet.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "scenario/run_config.h"
#include "storage/status.h"
#include "worker/job_runner.h"

namespace sorter::worker {

// Invalid configuration -> InvalidArgument, numerical trouble -> FailedPrecondition,
// cancellation -> Cancelled.
Status ToStatus(const engine::EngineError& e);

// Fills provenance (engine version, commit, host, time) for a finished run.
void FillProvenance(uint64_t seed, int threads, double wall_time_seconds, v1::Provenance* out);
// The jet the run flew, as its source resolved it (engine/fluid/jet_source.h): name, exit
// speed, starting diameter and momentum flux per outlet. `grid_name` non-empty: the run blew
// that imported field, and the numbers are those of its analytic twin.
void FillJetProvenance(const engine::TwinJetConfig& jet, const std::string& grid_name, v1::Provenance* out);

// Writes `results` with the effective scenario (every default spelled out) to
// request.output_path, then sets results->job and results->result_file.
Status WriteRunResults(const RunRequest& request, const std::string& run_kind, const v1::Scenario& effective,
                       v1::Results* results);

// One function per run kind; each validates what it maps (InvalidArgument naming the field).
Status RunAdjustmentJob(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                        v1::Results* results);
Status RunTransportJob(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                       v1::Results* results);
Status RunSceneJob(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results);
Status RunSortingJob(scenario::RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                     v1::Results* results);

}  // namespace sorter::worker
