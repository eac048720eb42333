// The sorting run kind (PHYSICS.md §5, §7, seed §6) as a worker job. The result file is
// written in two steps so that the nozzle log never has to fit in one message: the tables
// under "<output>.staged" (WriteRunResults), then the log appended to it in blocks, which
// publishes the file under its final name (storage/nozzle_log_file.h, write order there).
// It continues from RunRequest::resume_state when given (docs/checkpoints.md).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <thread>

#include "engine/sorting/run/sorting_run.h"
#include "storage/nozzle_log_file.h"
#include "storage/snapshot_file.h"
#include "worker/run_common.h"
#include "worker/snapshot_output.h"
#include "scenario/sorting_convert.h"
#include "worker/sorting_result_convert.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

Status WriteNozzleLog(const std::vector<engine::sorting::NozzleLogRow>& log, int nozzle_count,
                      const std::string& staged, const std::string& final_path) {
  storage::NozzleLogWriter writer;
  if (Status s = writer.Open(staged, nozzle_count); !s.ok()) return s;
  storage::NozzleLogRows block;
  for (size_t first = 0; first < log.size(); first += storage::kNozzleLogChunkRows) {
    NozzleLogBlock(log, first, storage::kNozzleLogChunkRows, &block);
    if (Status s = writer.Append(block); !s.ok()) return s;
  }
  return writer.Publish(final_path);
}

}  // namespace

Status RunSortingJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                     v1::Results* results) {
  engine::sorting::SortingRunConfig config = std::get<engine::sorting::SortingRunConfig>(std::move(compiled));
  if (config.threads == 0) config.threads = request.threads;
  // 0 = all cores; the engine wants a count, for the DEM and for the optimiser.
  if (config.threads <= 0) config.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  config.adjustment.threads = config.threads;
  const int threads = config.threads;

  engine::sorting::SortingRunResult run;
  engine::EngineError e;
  bool resumed = false;
  if (!request.resume_state.empty()) {
    // Checkpoints (docs/checkpoints.md): continue where the earlier attempt stopped, with
    // the thread counts it ran with (bit-identity needs them; the effective scenario says so).
    engine::sorting::SortingStateInfo info;
    bool refused = true;
    e = engine::sorting::InspectSortingState(request.resume_state, &info);
    if (e.ok()) {
      config.threads = info.threads;
      config.adjustment.threads = info.adjustment_threads;
      e = engine::sorting::ResumeSorting(config, request.resume_state, observer, &run, &refused);
    }
    if (refused) {
      if (request.report != nullptr) request.report->resume_refused = e.message;
      config.threads = threads;
      config.adjustment.threads = threads;
    } else {
      resumed = true;
      if (request.report != nullptr) {
        request.report->resumed = true;
        request.report->resumed_at = info.simulated_time;
        request.report->resumed_step = info.step;
        request.report->step_count = info.step_count;
      }
    }
  }
  // Snapshots (snapshot_interval > 0) go to a sidecar file while the run goes and are
  // copied into the result before it is published (worker/snapshot_output.h). Such a run
  // takes no checkpoints, so it is never resumed.
  std::unique_ptr<SnapshotOutput> snapshots;
  if (config.snapshot_interval > 0.0 && !resumed) snapshots = std::make_unique<SnapshotOutput>(request.output_path);
  if (!resumed) e = engine::sorting::RunSorting(config, observer, &run, snapshots.get(), config.snapshot_interval);
  if (Status s = ToStatus(e); !s.ok()) return s;
  if (snapshots && snapshots->started()) {
    if (Status s = snapshots->Finish(); !s.ok()) return s;
  }

  v1::Results out;
  *out.mutable_sorting() = ToSortingResult(run);
  FillProvenance(config.seed, run.threads, run.summary.wall_time_seconds, out.mutable_provenance());
  {
    const v1::JetField& jet = scenario.jet();
    FillJetProvenance(config.jet, config.field ? (jet.grid_asset().empty() ? jet.grid_file() : jet.grid_asset()) : "",
                      out.mutable_provenance());
  }
  RunRequest staged = request;
  staged.output_path = request.output_path + ".staged";
  // The file records the effective scenario: every default the run used is spelled out.
  Status s = WriteRunResults(staged, "sorting", FromSortingRunConfig(config, scenario), &out);
  const bool with_frames = snapshots && snapshots->started();
  if (s.ok() && with_frames) s = storage::CopySnapshotsInto(staged.output_path, snapshots->h5_path());
  if (s.ok()) s = WriteNozzleLog(run.nozzle_log, config.nozzle_count, staged.output_path, request.output_path);
  std::error_code ignored;
  std::filesystem::remove(staged.output_path, ignored);
  if (with_frames) {
    std::filesystem::remove(snapshots->h5_path(), ignored);
    std::filesystem::remove(snapshots->xdmf_path(), ignored);
  }
  if (!s.ok()) return s;
  const std::string result_name = std::filesystem::path(request.output_path).filename().string();
  // Offline (sorter-sim) the index goes next to the file; the server writes its own when
  // the file is downloaded with its companions.
  if (with_frames && request.job_id == "offline") {
    if (Status x = storage::WriteXdmfIndex(request.output_path, snapshots->xdmf_path(), result_name); !x.ok()) return x;
  }
  out.set_result_file(result_name);
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
