// Per-tenant quotas (proto/sorter/v1/auth.proto TenantQuotas, DESIGN.md §3:
// RESOURCE_EXHAUSTED for quotas; docs/job-lifecycle.md "Quotas"). Each refusal names the
// quota, its limit and the current use, e.g. "quota max_queued_jobs of tenant acme: limit
// 2, in use 2, this job needs 1 more".
//
// Where each quota holds:
//  - the cost units (sphere-steps, flight steps, simulated seconds, peak particles,
//    output bytes; scenario/job_cost.h) and sweep points: CheckQuotas, from the request's
//    cost estimate alone, before anything touches the store. Each tenant quota of these
//    units has a server-wide twin (JobCeilings, sorterd --max-job-*), which holds for every
//    tenant, authenticated or not. The old names max_particles and max_simulated_time are
//    aliases of max_job_peak_particles and max_job_simulated_seconds: the smaller non-zero
//    limit holds, and the refusal names the field that set it.
//  - queued jobs: inside the job store, in the transaction that inserts the job
//    (storage::NewJob::max_queued_jobs), so concurrent creates cannot overshoot it. Counted
//    are the tenant's QUEUED jobs that workers can run (sweep parents are bookkeeping) plus
//    the jobs this request queues (1, or a sweep's points not served from the result
//    cache). A result-cache hit queues nothing and is never refused by it.
//  - running jobs: at lease time. LeaseNext skips a tenant's jobs while it has
//    max_running_jobs RUNNING (storage::LeaseLimits, from RunningJobLimits), so its queued
//    work waits instead of being refused.
//  - stored bytes (max_stored_bytes): CheckStorageQuota, at CreateJob against the job's
//    expected output and at UploadAsset against the upload's size, from the server's
//    index of what each tenant keeps (server/stored_bytes.h).
// CreateJob answers a repeated request_id before any of these: a retried create of an
// accepted job is never refused because the tenant is at a quota now.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <map>
#include <string>

#include "scenario/job_cost.h"
#include "server/tenant.h"
#include "sorter/v1/auth.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

// Server-wide ceilings of one job's cost estimate (sorterd --max-job-*); 0 = none.
// The defaults refuse what no sorter study needs (a cylinder lifted for 1e298 s, a
// drum turning once a millennium) while leaving the seed's whole §6 sweep (about 1e12
// sphere-steps, 1,320 s simulated) well inside; operators tighten them.
struct JobCeilings {
  double sphere_steps = 1e13;
  double flight_steps = 1e12;
  double simulated_seconds = 1e5;
  int64_t peak_particles = 1'000'000;
  int64_t output_bytes = int64_t{64} << 30;
};

// OK, or RESOURCE_EXHAUSTED naming the first limit the job's estimate exceeds: a server
// ceiling ("server limit --max-job-sphere-steps: 1e+13, this job's estimate is ...") or a
// tenant quota ("quota max_job_sphere_steps of tenant acme: limit ..."), with the whole
// estimate. Reads nothing: the job-count quotas hold in the store.
grpc::Status CheckQuotas(const Tenant& tenant, const JobCeilings& ceilings, const scenario::JobCost& cost,
                         const v1::Scenario& scenario);

// What a tenant keeps on the server (server/stored_bytes.h).
struct StoredUse {
  int64_t result_bytes = 0;
  int64_t asset_bytes = 0;
};
// OK, or RESOURCE_EXHAUSTED when `use` plus `adding` bytes would pass the tenant's
// max_stored_bytes: "quota max_stored_bytes of tenant acme: limit 100 MB stored, in use
// 98 MB (results 90 MB, assets 8 MB), this job's expected output adds 4 MB; free space
// with DeleteResults ...". `what` says what adds ("this job's expected output adds").
grpc::Status CheckStorageQuota(const Tenant& tenant, const StoredUse& use, int64_t adding, const std::string& what);
// "3.2 MB".
std::string MegaBytes(int64_t bytes);

// The running-job limits for LeaseNext: every tenant with max_running_jobs > 0.
storage::LeaseLimits RunningJobLimits(const v1::AuthConfig& config);
// The same from an --auth-config file (protobuf JSON of v1::AuthConfig).
Status LoadRunningJobLimits(const std::string& auth_config_path, storage::LeaseLimits* out);

}  // namespace sorter::server
