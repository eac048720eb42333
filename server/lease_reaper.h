// Returns the jobs of lost workers to the queue: a thread that periodically calls
// JobStore::ExpireLeases (RUNNING with a lapsed lease -> QUEUED, or FAILED/CANCELLED; see
// storage/FORMAT.md, state machine) and tells the watchers of every job it changed.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "server/job_events.h"
#include "storage/job_store.h"

namespace sorter::server {

class LeaseReaper {
 public:
  // `store` and `events` must outlive the reaper. `on_job_finished` (may be empty) is called
  // with every job an expiry moved to a terminal state (sweeps: SweepJobs::OnJobFinished).
  LeaseReaper(storage::JobStore* store, JobEvents* events,
              std::chrono::milliseconds period = std::chrono::milliseconds(500),
              std::function<void(const std::string& job_id)> on_job_finished = {});
  ~LeaseReaper();  // stops the thread
  LeaseReaper(const LeaseReaper&) = delete;
  LeaseReaper& operator=(const LeaseReaper&) = delete;

  void Start();
  // Stops and joins the thread; idempotent. Returns within one store call.
  void Stop();

  // One pass, also usable without the thread (tests).
  void RunOnce();

 private:
  void Loop();

  storage::JobStore* const store_;
  JobEvents* const events_;
  const std::chrono::milliseconds period_;
  const std::function<void(const std::string& job_id)> on_job_finished_;

  std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false;  // guarded by mu_
  std::thread thread_;
};

}  // namespace sorter::server
