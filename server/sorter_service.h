// sorter.v1.SorterService: the public API for clients (sync gRPC API; each call runs on a
// thread of gRPC's pool). The class holds no state of its own beyond its options: jobs
// live in the JobStore, change notifications go through JobEvents, so any number of
// handler threads can run at once.
//
// CreateJob, in this order (docs/job-lifecycle.md): authenticate; validate (nothing is
// stored for a bad request); a repeated request_id returns the existing job (before any
// quota, so a retried create is never refused); the size quotas (job_quotas.h); then one
// store transaction does the result cache lookup, the max_queued_jobs check and the
// insert.
#pragma once

#include <chrono>
#include <string>

#include "server/asset_store.h"
#include "server/auth_config.h"
#include "server/child_specs.h"
#include "scenario/asset_policy.h"
#include "server/job_events.h"
#include "server/job_quotas.h"
#include "server/result_retention.h"
#include "server/stored_bytes.h"
#include "server/sweep_jobs.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "storage/job_store.h"

namespace sorter::server {

struct SorterServiceOptions {
  std::string results_dir;              // where completed jobs' HDF5 files are (DIR/results)
  // Reported by GetCapabilities, and part of every result-cache key (results of an
  // unchanged scenario may change with the engine).
  std::string engine_version = "0.1.0";
  // WatchJob re-reads the job at least this often even without a notification (a change
  // made by another process sharing the database would not notify this one).
  std::chrono::milliseconds watch_poll = std::chrono::seconds(1);
  // Sweep jobs (creation, cancel of the children, aggregation); must outlive the service.
  // Null: CreateJob refuses sweeps with UNIMPLEMENTED.
  SweepJobs* sweeps = nullptr;
  // Tenants and their tokens and quotas (server/tenant.h); must outlive the service.
  // Null: auth off, every caller is tenant "local" (a single-user local install).
  const AuthConfig* auth = nullptr;
  // Which server files a scenario may name (sorterd --asset-dir; scenario/asset_policy.h).
  // The default refuses every path: tenants send meshes as content.
  scenario::AssetPolicy assets;
  // Server-wide ceilings of every job's cost estimate (sorterd --max-job-*).
  JobCeilings ceilings;
  // Tenants' uploaded assets (asset_store.h); null: UploadAsset is UNIMPLEMENTED and a
  // scenario naming an asset is refused. Must outlive the service.
  AssetStore* asset_store = nullptr;
  // What each tenant keeps, for max_stored_bytes (stored_bytes.h); null: not checked.
  StoredBytes* stored = nullptr;
  // Removes result files for DeleteResults (result_retention.h); null: UNIMPLEMENTED.
  ResultRetention* retention = nullptr;
};

class SorterServiceImpl final : public v1::SorterService::Service {
 public:
  // `store` and `events` must outlive the service.
  SorterServiceImpl(storage::JobStore* store, JobEvents* events, SorterServiceOptions options);

  grpc::Status CreateJob(grpc::ServerContext* ctx, const v1::CreateJobRequest* req, v1::Job* resp) override;
  grpc::Status GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::Job* resp) override;
  grpc::Status ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req,
                        v1::ListJobsResponse* resp) override;
  grpc::Status CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::Job* resp) override;
  // DEAD_LETTER/FAILED -> QUEUED (docs/job-lifecycle.md, "RetryJob").
  grpc::Status RetryJob(grpc::ServerContext* ctx, const v1::RetryJobRequest* req, v1::Job* resp) override;
  grpc::Status WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                        grpc::ServerWriter<v1::Job>* writer) override;
  grpc::Status GetResults(grpc::ServerContext* ctx, const v1::GetResultsRequest* req, v1::Results* resp) override;
  grpc::Status GetCapabilities(grpc::ServerContext* ctx, const v1::GetCapabilitiesRequest* req,
                               v1::Capabilities* resp) override;
  // Pages the nozzle log of a SUCCEEDED sorting job's result file (activation_paging.h).
  grpc::Status ListActivations(grpc::ServerContext* ctx, const v1::ListActivationsRequest* req,
                               v1::ListActivationsResponse* resp) override;
  grpc::Status UploadAsset(grpc::ServerContext* ctx, grpc::ServerReader<v1::AssetChunk>* reader,
                           v1::Asset* resp) override;
  // Removes a finished job's result files, a sweep's with its points' (result_retention.h).
  grpc::Status DeleteResults(grpc::ServerContext* ctx, const v1::DeleteResultsRequest* req, v1::Job* resp) override;
  // Streams one file of a finished job from an offset (header with size and SHA-256 first).
  grpc::Status GetResultFile(grpc::ServerContext* ctx, const v1::GetResultFileRequest* req,
                             grpc::ServerWriter<v1::ResultFileChunk>* writer) override;

 private:
  // ToApiJob of the record with a sweep point's whole spec filled in (child_specs.h).
  Status ApiJob(storage::JobRecord record, v1::Job* out);
  // What the tenant keeps now, for its max_stored_bytes (zeros without options_.stored or
  // without that quota).
  StoredUse StoredUseOf(const Tenant& tenant) const;

  storage::JobStore* const store_;
  JobEvents* const events_;
  ChildSpecs child_specs_{store_};
  const SorterServiceOptions options_;
  const std::string results_dir_abs_;  // absolute form of options_.results_dir, for result_path
};

}  // namespace sorter::server
