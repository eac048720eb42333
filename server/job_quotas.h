// Per-tenant quotas (proto/sorter/v1/auth.proto TenantQuotas, DESIGN.md §3:
// RESOURCE_EXHAUSTED for quotas; docs/job-lifecycle.md "Quotas"). Each refusal names the
// quota, its limit and the current use, e.g. "quota max_queued_jobs of tenant acme: limit
// 2, in use 2, this job needs 1 more".
//
// Where each quota holds:
//  - particles, simulated time, sweep points: CheckQuotas, from the request alone, before
//    anything touches the store. Measured is what is cheaply known before any run:
//    explicit particles of the run (scene particles, sorting particles; a sweep's base;
//    particles fed at run time by a mass flow are not counted) and the run's `duration`
//    (a sorting run's default when unset; kinds without a duration field have none).
//  - queued jobs: inside the job store, in the transaction that inserts the job
//    (storage::NewJob::max_queued_jobs), so concurrent creates cannot overshoot it. Counted
//    are the tenant's QUEUED jobs that workers can run (sweep parents are bookkeeping) plus
//    the jobs this request queues (1, or a sweep's points not served from the result
//    cache). A result-cache hit queues nothing and is never refused by it.
//  - running jobs: at lease time. LeaseNext skips a tenant's jobs while it has
//    max_running_jobs RUNNING (storage::LeaseLimits, from RunningJobLimits), so its queued
//    work waits instead of being refused.
// CreateJob answers a repeated request_id before any of these: a retried create of an
// accepted job is never refused because the tenant is at a quota now.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <map>
#include <string>

#include "server/tenant.h"
#include "sorter/v1/auth.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

struct JobSize {
  int64_t particles = 0;
  double simulated_time = 0.0;  // s, 0 = not known from the request
  int64_t points = 1;           // jobs this request queues (a sweep's grid size)
  bool sweep = false;
};

JobSize SizeOfJob(const v1::Scenario& scenario);

// OK, or RESOURCE_EXHAUSTED naming the first size quota (particles, simulated time, sweep
// points) the job would exceed. Reads nothing: the job-count quotas hold in the store.
grpc::Status CheckQuotas(const Tenant& tenant, const v1::Scenario& scenario);

// The running-job limits for LeaseNext: every tenant with max_running_jobs > 0.
storage::LeaseLimits RunningJobLimits(const v1::AuthConfig& config);
// The same from an --auth-config file (protobuf JSON of v1::AuthConfig).
Status LoadRunningJobLimits(const std::string& auth_config_path, storage::LeaseLimits* out);

}  // namespace sorter::server
