// The transport run kind (PHYSICS.md §7, seed §4.1) as a worker job. It continues from
// RunRequest::resume_state when given (docs/checkpoints.md).
#include <algorithm>
#include <thread>

#include "engine/dem/transport/transport_study.h"
#include "worker/run_common.h"
#include "worker/snapshot_output.h"
#include "scenario/transport_convert.h"
#include "worker/transport_result_convert.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)

Status RunTransportJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                       v1::Results* results) {
  engine::dem::TransportStudyConfig config = std::get<engine::dem::TransportStudyConfig>(std::move(compiled));
  if (config.threads == 0) config.threads = request.threads;
  // 0 = all cores; the transport engine wants a count.
  if (config.threads <= 0) config.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = config.threads;
  // Snapshots of the first point go to a sidecar file next to the result file.
  SnapshotOutput snapshots(request.output_path);
  if (config.snapshot_interval > 0.0) config.snapshots = &snapshots;

  engine::dem::TransportStudyResult study;
  engine::EngineError e;
  bool resumed = false;
  if (!request.resume_state.empty()) {
    // Checkpoints (docs/checkpoints.md): continue where the earlier attempt stopped, with
    // the thread count it ran with (bit-identity needs it).
    engine::dem::TransportStateInfo info;
    bool refused = true;
    e = engine::dem::InspectTransportState(request.resume_state, &info);
    if (e.ok()) {
      config.threads = info.threads;
      e = engine::dem::ResumeTransportStudy(config, request.resume_state, observer, &study, &refused);
    }
    if (refused) {
      if (request.report != nullptr) request.report->resume_refused = e.message;
      config.threads = threads;
    } else {
      resumed = true;
      if (request.report != nullptr) {
        request.report->resumed = true;
        request.report->resumed_at = info.simulated_time;
        request.report->resumed_step = info.point * info.step_count + info.step;
        request.report->step_count = info.point_count * info.step_count;
      }
    }
  }
  if (!resumed) e = engine::dem::RunTransportStudy(config, observer, &study);
  if (Status s = ToStatus(e); !s.ok()) return s;
  if (config.snapshots != nullptr) {
    if (Status s = snapshots.Finish(); !s.ok()) return s;
  }

  v1::Results out;
  *out.mutable_transport() = ToTransportResult(study);
  FillProvenance(config.seed, study.threads, study.wall_time_seconds, out.mutable_provenance());
  // The file records the effective scenario: every default the run used is spelled out.
  if (Status s = WriteRunResults(request, "transport", FromTransportStudyConfig(config, scenario), &out); !s.ok()) {
    return s;
  }
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
