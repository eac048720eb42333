// The convergence run kind as a worker job: the subject's ladder through the engine
// (progress per rung through the RunObserver), the work-precision table into the result
// file.
#include "worker/run_convergence.h"

#include <algorithm>
#include <thread>

#include "engine/runs/convergence/convergence_run.h"
#include "scenario/convergence_convert.h"
#include "worker/convergence_result_convert.h"
#include "worker/run_common.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)

Status RunConvergenceJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                         v1::Results* results) {
  engine::convergence::ConvergenceConfig config = std::get<engine::convergence::ConvergenceConfig>(std::move(compiled));
  // The DEM subjects time one clump or one pair on one thread (rows comparable across
  // machines); a sorting base runs on the job's threads like a sorting job.
  int threads = config.sorting.sorting.threads;
  if (threads == 0) threads = request.threads;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  config.sorting.sorting.threads = threads;
  config.sorting.sorting.adjustment.threads = threads;
  config.flight_2d.study.threads = 1;

  engine::convergence::ConvergenceResult run;
  if (Status s = ToStatus(engine::convergence::RunConvergence(config, observer, &run)); !s.ok()) return s;

  v1::Results out;
  *out.mutable_convergence() = ToConvergenceResult(run);
  const bool sorting = config.subject == engine::convergence::Subject::kSorting;
  const uint64_t seed = sorting ? config.sorting.sorting.seed : scenario.seed();
  FillProvenance(seed, sorting ? threads : 1, run.wall_time_seconds, out.mutable_provenance());
  if (Status s = WriteRunResults(request, "convergence", FromConvergenceConfig(config, scenario), &out); !s.ok()) {
    return s;
  }
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
