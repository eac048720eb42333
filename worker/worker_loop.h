// The worker process's main loop (DESIGN.md §2, STYLE.md 11): lease a job from the
// server, run it while a second thread heartbeats with progress, then upload the result
// file (CompleteJob) or report the failure. The same protocol serves local workers that
// sorterd starts and remote workers on other hosts.
//
// Threads: the loop thread leases and runs the engine; a heartbeat thread per job sends
// the latest progress every `heartbeat_seconds` and turns "cancel requested" or "lease
// lost" answers into a stop flag the engine polls, so a cancel takes effect within a
// heartbeat plus one optimiser generation (well under a second).
//
// Checkpoints (docs/checkpoints.md): a lease with has_checkpoint first downloads the
// job's checkpoint (CheckpointService) and the run resumes from it. While a run goes, the
// engine is asked for its state every `checkpoint_seconds` of wall time; an uploader
// thread per job sends it (CheckpointService.UploadCheckpoint, fenced by the lease token)
// while the engine runs on. A state is taken only when the previous one has been sent, so
// a slow link delays checkpoints rather than piling them up.
//
// Logs: structured lines (rpc/structured_log.h), one event each.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "scenario/asset_policy.h"
#include "sorter/v1/checkpoint_service.grpc.pb.h"
#include "sorter/v1/worker_service.grpc.pb.h"
#include "storage/status.h"

namespace sorter::worker {

struct WorkerOptions {
  std::string worker_id;
  int threads = 0;                  // engine threads per job; 0 = all cores
  std::string scratch_dir;          // local result files before upload
  int max_jobs = 0;                 // stop after this many jobs; 0 = never
  double idle_poll_seconds = 0.2;   // wait between leases when the queue is empty (doubles to 2 s)
  double heartbeat_seconds = 0.25;
  double checkpoint_seconds = 60;   // wall time between checkpoints of a run; 0 = none
  scenario::AssetPolicy assets;     // --asset-dir: the server files a scenario may name
};

class WorkerLoop {
 public:
  WorkerLoop(std::shared_ptr<grpc::Channel> channel, WorkerOptions options);
  // Returns the number of jobs it ran to an outcome it reported.
  int Run();
  // Safe to call from a signal handler.
  void Stop() { stop_.store(true); }

 private:
  bool ProcessJob(const v1::LeaseJobResponse& lease);
  // The assets the job names (scenario/asset_policy.h AssetsOf), fetched under its lease
  // into the scratch folder and checked against their digests: into assets->fetched.
  Status FetchAssets(const v1::Job& job, const std::string& token, scenario::AssetPolicy* assets,
                     std::vector<std::string>* files);
  // FailJob with `why` (cancelled: the acknowledgement of a cancel); whether it was taken.
  bool ReportFailure(const std::string& job_id, const std::string& token, const Status& why, bool cancelled);
  // The job's checkpoint into *state, or false (logged) when there is none to use.
  bool DownloadCheckpoint(const v1::Job& job, const std::string& token, std::string* state);

  std::unique_ptr<v1::WorkerService::Stub> stub_;
  std::unique_ptr<v1::CheckpointService::Stub> checkpoints_;
  WorkerOptions options_;
  std::atomic<bool> stop_{false};
};

}  // namespace sorter::worker
