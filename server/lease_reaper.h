// Returns the jobs of lost workers to the queue and enforces wall-time limits: a thread
// that periodically
//  1. asks every RUNNING job past its wall-time limit to stop (JobStore::StopOverdue: the
//     worker sees cancel_requested at its next heartbeat; its acknowledgement, or the
//     lapse of its lease, ends the job FAILED with DEADLINE_EXCEEDED), then
//  2. reclaims lapsed leases (JobStore::ReclaimExpiredLeases: a lost worker's job goes back
//     to QUEUED with backoff, or to DEAD_LETTER once its lost-worker attempts ran out; a job
//     that was asked to stop ends as the stop says),
// and tells the watchers of every job it changed (docs/job-lifecycle.md).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "server/job_events.h"
#include "server/periodic_task.h"
#include "storage/job_store.h"

namespace sorter::server {

struct LeaseReaperOptions {
  std::chrono::milliseconds period{500};
  // Retries of lost workers (sorterd --max-lost-worker-attempts, --retry-backoff-seconds, ...).
  storage::RetryPolicy retry;
  // The wall-time limit of jobs whose spec sets none (sorterd --max-job-wall-seconds);
  // 0 = no limit.
  int64_t default_max_wall_us = 0;
  // Called with every job a pass moved to a terminal state (sweeps: SweepJobs::OnJobFinished);
  // may be empty. Also called for re-queued jobs, which the hook ignores.
  std::function<void(const std::string& job_id)> on_job_finished;
};

class LeaseReaper {
 public:
  // `store` and `events` must outlive the reaper.
  LeaseReaper(storage::JobStore* store, JobEvents* events, LeaseReaperOptions options);
  LeaseReaper(storage::JobStore* store, JobEvents* events,
              std::chrono::milliseconds period = std::chrono::milliseconds(500),
              std::function<void(const std::string& job_id)> on_job_finished = {});
  ~LeaseReaper();  // stops the thread
  LeaseReaper(const LeaseReaper&) = delete;
  LeaseReaper& operator=(const LeaseReaper&) = delete;

  void Start() {
    task_.Start(options_.period, [this] { RunOnce(); });
  }
  // Stops and joins the thread; idempotent. Returns within one store call.
  void Stop() { task_.Stop(); }

  // One pass, also usable without the thread (tests).
  void RunOnce();

 private:
  storage::JobStore* const store_;
  JobEvents* const events_;
  const LeaseReaperOptions options_;
  PeriodicTask task_;  // last: stopped before the members it uses go
};

}  // namespace sorter::server
