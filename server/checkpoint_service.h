// sorter.v1.CheckpointService (proto/sorter/v1/checkpoint_service.proto,
// docs/checkpoints.md): one checkpoint per running job in <data>/checkpoints/<job id>.h5
// (storage/checkpoint_file.h), uploaded by the worker that holds the lease and downloaded
// by the worker of the next attempt.
//
// Fencing: both calls need the job RUNNING under exactly the caller's lease token
// (JobStore::GetById), else FAILED_PRECONDITION and nothing changes. Upload checks before
// it accepts any data and again, under the service's file lock, right before the new file
// replaces the old one; Download checks before it reads. (A lease that lapses in the
// microseconds between that last check and the rename can still let one stale upload
// through. That costs at most work, never correctness: every checkpoint of a job is a state
// of the same deterministic run, so resuming from any of them gives the same result.)
//
// Replacement is write-then-rename: a crash of the server mid-upload leaves the previous
// checkpoint intact and at most a <job id>.h5.tmp, which RemoveOrphans deletes at start-up
// with the checkpoints of jobs that ended while the server was down.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include "server/auth_config.h"
#include "sorter/v1/checkpoint_service.grpc.pb.h"
#include "storage/job_store.h"

namespace sorter::server {

struct CheckpointServiceOptions {
  std::string checkpoints_dir;                        // <data>/checkpoints (created if missing)
  uint64_t max_checkpoint_bytes = uint64_t{1} << 30;  // refuse larger uploads (INVALID_ARGUMENT)
  const AuthConfig* auth = nullptr;                   // worker tokens; null: auth off
};

class CheckpointServiceImpl final : public v1::CheckpointService::Service {
 public:
  // `store` must outlive the service.
  CheckpointServiceImpl(storage::JobStore* store, CheckpointServiceOptions options);

  grpc::Status UploadCheckpoint(grpc::ServerContext* ctx, grpc::ServerReader<v1::CheckpointChunk>* reader,
                                v1::UploadCheckpointResponse* resp) override;
  grpc::Status DownloadCheckpoint(grpc::ServerContext* ctx, const v1::DownloadCheckpointRequest* req,
                                  grpc::ServerWriter<v1::CheckpointChunk>* writer) override;

  // Whether the job has a checkpoint (LeaseJobResponse.has_checkpoint).
  bool Has(const std::string& job_id) const;
  // Deletes the job's checkpoint if the job is terminal (the on_job_finished hook: called
  // after every terminal transition, and also after a retry, which keeps it).
  void OnJobFinished(const std::string& job_id);
  // Start-up: deletes *.tmp leftovers and the checkpoints of jobs that are terminal or
  // unknown. Returns how many files it removed.
  int RemoveOrphans();
  // Retention (server/result_retention.h): deletes the checkpoints last written before
  // `cutoff_us` (microseconds since the epoch) of jobs that are not RUNNING. Returns how many.
  int RemoveNotRunningOlderThan(int64_t cutoff_us);

  std::string PathOf(const std::string& job_id) const;

 private:
  // OK when the job is RUNNING under `token`.
  grpc::Status CheckLease(const std::string& job_id, const std::string& token, storage::JobRecord* record) const;

  storage::JobStore* const store_;
  const CheckpointServiceOptions options_;
  // Serialises the fence check + write + rename of uploads, reads and deletions.
  mutable std::mutex files_mu_;
};

}  // namespace sorter::server
