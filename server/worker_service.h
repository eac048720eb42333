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
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "server/auth_config.h"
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
  // Worker tokens (server/tenant.h CheckWorker); must outlive the service. Null: auth off.
  const AuthConfig* auth = nullptr;
};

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

 private:
  // Writes <result>.particles.xdmf beside a stored result that carries /snapshots.
  void WriteSnapshotIndex(const std::string& final_path, const std::string& file_name);
  // Receives, checks and publishes the file (steps 2-5 above).
  grpc::Status ReceiveResult(grpc::ServerReader<v1::CompleteJobChunk>* reader, const v1::CompleteJobHeader& header,
                             int attempt);
  double LeaseSeconds() const;

  storage::JobStore* const store_;
  JobEvents* const events_;
  const WorkerServiceOptions options_;

  // Jobs with an upload in progress: a retried CompleteJob must not write the same .tmp
  // while the first stream is still being received.
  std::mutex uploads_mu_;
  std::set<std::string> uploads_;  // guarded by uploads_mu_
};

}  // namespace sorter::server
