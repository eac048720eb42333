// Runs one scenario with the engine and writes its HDF5 result file: the part of a
// worker that knows nothing of leases or the network, shared by `sorter-worker` and the
// offline `sorter-sim`.
#pragma once

#include <string>

#include "engine/core/run_observer.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"

namespace sorter::worker {

struct RunRequest {
  std::string job_id;          // written into the file; "offline" for sorter-sim
  std::string output_path;     // final HDF5 path (written via a .tmp and renamed)
  int threads = 0;             // used when the scenario leaves threads at 0; 0 = all cores
};

// Engine errors become: invalid configuration -> InvalidArgument, numerical trouble ->
// FailedPrecondition (with the cause), cancellation -> Cancelled. *results is filled on
// success (with result_file set to the output's base name).
Status RunScenario(const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results);

}  // namespace sorter::worker
