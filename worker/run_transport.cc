// The transport run kind (PHYSICS.md §7, seed §4.1) as a worker job.
#include <algorithm>
#include <thread>

#include "engine/dem/transport/transport_study.h"
#include "worker/run_common.h"
#include "worker/snapshot_output.h"
#include "worker/transport_convert.h"
#include "worker/transport_result_convert.h"

namespace sorter::worker {

Status RunTransportJob(const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                       v1::Results* results) {
  engine::dem::TransportStudyConfig config;
  std::string error;
  if (!ToTransportStudyConfig(scenario, &config, &error)) return Status::InvalidArgument(error);
  if (config.threads == 0) config.threads = request.threads;
  // 0 = all cores; the transport engine wants a count.
  if (config.threads <= 0) config.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Snapshots of the first point go to a sidecar file next to the result file.
  SnapshotOutput snapshots(request.output_path);
  if (config.snapshot_interval > 0.0) config.snapshots = &snapshots;

  engine::dem::TransportStudyResult study;
  if (Status s = ToStatus(engine::dem::RunTransportStudy(config, observer, &study)); !s.ok()) return s;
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
