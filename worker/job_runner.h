// Runs one scenario with the engine and writes its HDF5 result file: the part of a
// worker that knows nothing of leases or the network, shared by `sorter-worker` and the
// offline `sorter-sim`.
#pragma once

#include <string>

#include "engine/core/run_observer.h"
#include "scenario/asset_policy.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"

namespace sorter::worker {

// What a run says about checkpoints it resumed from (docs/checkpoints.md).
struct RunReport {
  bool resumed = false;             // continued from RunRequest::resume_state
  double resumed_at = 0.0;          // s, the state's simulated time
  long long resumed_step = 0;       // steps the state had completed
  long long step_count = 0;         // steps of the whole run
  std::string resume_refused;       // why the state was not used (the run started over); "" = it was, or none given
};

struct RunRequest {
  std::string job_id;          // written into the file; "offline" for sorter-sim
  std::string output_path;     // final HDF5 path (written via a .tmp and renamed)
  int threads = 0;             // used when the scenario leaves threads at 0; 0 = all cores
  // A state from RunObserver::OnCheckpoint of an earlier attempt of the same scenario:
  // the run continues from it (the sorting and transport kinds; other kinds start over). A state the
  // engine refuses (damaged, another engine or scenario) is reported in report->resume_refused
  // and the run starts from scratch. The run checkpoints whenever the observer asks.
  std::string resume_state = {};
  RunReport* report = nullptr;  // optional
  // Which server files the scenario may name (meshes, fields): sorter-worker's
  // --asset-dir, or the user's own files for sorter-sim (scenario/asset_policy.h).
  scenario::AssetPolicy assets = {};
  // The scenario's field path in messages: a job's "spec.scenario", sorter-sim's file's
  // "scenario".
  std::string scenario_path = "spec.scenario";
};

// Engine errors become: invalid configuration -> InvalidArgument, numerical trouble ->
// FailedPrecondition (with the cause), cancellation -> Cancelled. *results is filled on
// success (with result_file set to the output's base name).
Status RunScenario(const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results);

}  // namespace sorter::worker
