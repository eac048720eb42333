// Per-tenant quotas checked by CreateJob (proto/sorter/v1/auth.proto TenantQuotas,
// DESIGN.md §3: RESOURCE_EXHAUSTED for quotas). Each refusal names the quota, its limit and
// the current use, e.g. "quota max_queued_jobs of tenant acme: limit 2, in use 2, this
// job needs 1 more".
//
// What is measured is what is cheaply known from the request, before any run:
//  - particles: explicit particles of the run (scene particles, sorting particles; a
//    sweep's base). Particles fed at run time by a mass flow are not counted.
//  - simulated time: the run's `duration` (a sorting run's default when unset). Kinds
//    without a duration field (adjustment, transport, calibration, convergence) have none.
//  - queued jobs: jobs of the tenant in QUEUED, plus the points this job adds (1, or a
//    sweep's grid size); running jobs: RUNNING at creation. The store leases by priority
//    and age for all tenants, so max_running_jobs refuses new work while the tenant is at
//    its limit rather than holding queued jobs back.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>

#include "server/tenant.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/job_store.h"

namespace sorter::server {

struct JobSize {
  int64_t particles = 0;
  double simulated_time = 0.0;  // s, 0 = not known from the request
  int64_t points = 1;           // jobs this request queues (a sweep's grid size)
  bool sweep = false;
};

JobSize SizeOfJob(const v1::Scenario& scenario);

// OK, or RESOURCE_EXHAUSTED naming the first quota the job would exceed. Reads the store
// for the job counts only when the tenant has such a limit.
grpc::Status CheckQuotas(storage::JobStore* store, const Tenant& tenant, const v1::Scenario& scenario);

}  // namespace sorter::server
