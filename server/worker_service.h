// sorter.v1.WorkerService: the pull protocol for workers, local or remote (DESIGN.md §2).
// The job store does the fencing: every call after LeaseJob presents the lease token, and
// a stale one is FAILED_PRECONDITION and changes nothing.
//
// CompleteJob receives the result file and makes it the job's result in this order, so
// that a SUCCEEDED job always has a complete, readable file and a failed upload leaves
// nothing behind (storage/FORMAT.md, write-then-rename):
//   1. header; the job must be RUNNING under this lease token (checked before any data);
//   2. stream into <results_dir>/<job_id>-a<attempt>.h5.tmp, at most the announced size;
//   3. fsync; check that it reads as a result file of this job (else INVALID_ARGUMENT);
//   4. rename to <job_id>-a<attempt>.h5, fsync the directory;
//   5. store->Complete (fenced). If the lease was lost meanwhile, the file is removed.
// Each attempt has its own file name, so a late worker of an old attempt can never
// replace the file of the current one.
//
// FailJob decides between a retry and the end (docs/job-lifecycle.md, "Retry classes"):
// a transient error (IsTransientJobError) goes back to the queue with backoff until
// RetryPolicy::max_failed_run_attempts, then DEAD_LETTER; any other error ends the job
// FAILED at once.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "server/asset_store.h"
#include "server/auth_config.h"
#include "server/child_specs.h"
#include "server/job_events.h"
#include "sorter/v1/worker_service.grpc.pb.h"
#include "storage/job_store.h"

namespace sorter::server {

struct WorkerServiceOptions {
  std::string results_dir;                              // DIR/results
  std::chrono::milliseconds lease = std::chrono::seconds(10);  // lease (and extension) length
  uint64_t max_result_bytes = uint64_t{1} << 30;       // hard cap on one uploaded file
  // Called with a job's id after this service moved it to a terminal state (complete,
  // fail, acknowledged cancel), once the store committed it; sorterd passes
  // SweepJobs::OnJobFinished so that a sweep finishes with its last point. May be empty.
  std::function<void(const std::string& job_id)> on_job_finished;
  // Whether a job has a checkpoint of an earlier attempt (CheckpointServiceImpl::Has):
  // LeaseJobResponse.has_checkpoint. May be empty (never).
  std::function<bool(const std::string& job_id)> has_checkpoint;
  // Worker tokens (server/tenant.h CheckWorker); must outlive the service. Null: auth off.
  const AuthConfig* auth = nullptr;
  // Tenants' assets that leased jobs name (FetchAsset); null: none. Must outlive the service.
  const AssetStore* asset_store = nullptr;
  // Retries of failed runs (sorterd --max-failed-run-attempts, --retry-backoff-seconds, ...).
  storage::RetryPolicy retry;
  // Tenants' max_running_jobs, applied when leasing (server/job_quotas.h RunningJobLimits).
  storage::LeaseLimits lease_limits;
};

// Whether a run that failed with this google.rpc code may succeed when run again:
// UNAVAILABLE, INTERNAL, UNKNOWN (and a failure without a code, 0), ABORTED, DATA_LOSS and
// RESOURCE_EXHAUSTED are conditions of the worker or its host (disk full, I/O errors, a
// lost connection, a crash in the engine); INVALID_ARGUMENT, FAILED_PRECONDITION (the
// engine's numerical trouble) and every other code come from the scenario itself and would
// fail again identically.
bool IsTransientJobError(int google_rpc_code);

class WorkerServiceImpl final : public v1::WorkerService::Service {
 public:
  // `store` and `events` must outlive the service.
  WorkerServiceImpl(storage::JobStore* store, JobEvents* events, WorkerServiceOptions options);

  grpc::Status LeaseJob(grpc::ServerContext* ctx, const v1::LeaseJobRequest* req,
                        v1::LeaseJobResponse* resp) override;
  grpc::Status Heartbeat(grpc::ServerContext* ctx, const v1::HeartbeatRequest* req,
                         v1::HeartbeatResponse* resp) override;
  grpc::Status CompleteJob(grpc::ServerContext* ctx, grpc::ServerReader<v1::CompleteJobChunk>* reader,
                           v1::CompleteJobResponse* resp) override;
  grpc::Status FailJob(grpc::ServerContext* ctx, const v1::FailJobRequest* req, v1::FailJobResponse* resp) override;
  grpc::Status FetchAsset(grpc::ServerContext* ctx, const v1::FetchAssetRequest* req,
                          grpc::ServerWriter<v1::AssetChunk>* writer) override;

 private:
  // Writes <result>.particles.xdmf beside a stored result that carries /snapshots.
  void WriteSnapshotIndex(const std::string& final_path, const std::string& file_name);
  // Receives, checks and publishes the file (steps 2-5 above).
  grpc::Status ReceiveResult(grpc::ServerReader<v1::CompleteJobChunk>* reader, const v1::CompleteJobHeader& header,
                             int attempt);
  double LeaseSeconds() const;
  // Metrics of a terminal transition this service just committed (not of a retry).
  void ObserveFinished(const std::string& job_id);

  storage::JobStore* const store_;
  JobEvents* const events_;
  ChildSpecs child_specs_{store_};  // a leased sweep point gets its whole spec
  const WorkerServiceOptions options_;

  // Jobs with an upload in progress: a retried CompleteJob must not write the same .tmp
  // while the first stream is still being received.
  std::mutex uploads_mu_;
  std::set<std::string> uploads_;  // guarded by uploads_mu_
};

}  // namespace sorter::server
