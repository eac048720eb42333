// Sweep jobs (DESIGN.md §2 item 5): a parent job that workers never lease, one child job
// per grid point (sweep_expansion.h), cancelled as one, aggregated into one table.
//
// Life of a sweep:
//   Create        validate and expand (sweep_validation.h), then JobStore::CreateWithChildren:
//                 the parent and every child in one transaction. Each point is looked
//                 up in the result cache on its own (docs/job-lifecycle.md): a point
//                 whose scenario already SUCCEEDED for the tenant is created SUCCEEDED
//                 with that result, so a repeated nightly sweep runs only the points
//                 that changed (all cached: the sweep is aggregated at once). The
//                 sweep's max_wall_seconds applies to each point.
//   run           workers lease the children like any sorting job; the first lease moves
//                 the parent to RUNNING; the parent's progress is its finished children.
//   cancel        JobStore::RequestCancel on the parent cancels the queued children and asks
//                 the running ones to stop; the parent ends CANCELLED when the last of them
//                 has stopped (at once when none was running).
//   finish        when the last child reaches a terminal state: read every child's result,
//                 write the table, then JobStore::FinishParent. A DEAD_LETTER point
//                 counts as failed.
//   retry         RetryJob of the parent re-queues its FAILED/DEAD_LETTER points; of a
//                 point, re-queues it and reopens an ended parent (OnRetried).
//
// Recovery order. The table is written before the store records the parent as finished,
// and both steps can be repeated:
//   1. a child's terminal transition is committed by the store (its own transaction);
//   2. TryFinish reads the children, writes <parent id>-sweep.h5 by write-then-rename
//      (storage/FORMAT.md) and
//   3. calls FinishParent, which changes the parent only while it is live and all its
//      children are terminal.
// A crash after 1 leaves a live parent whose children are all terminal; one after 2 also
// leaves a table file nobody points at yet. ResumeAll, called by sorterd at startup before
// it serves, finds such parents (JobStore::ListFinishableParents) and redoes 2-3, which
// rewrites the same rows. So no sweep stays unfinished across a restart.
//
// Threads: the hooks run on the threads of gRPC handlers and the lease reaper. One mutex
// serialises TryFinish, so children finishing together aggregate their parent once (the
// later call finds it terminal).
#pragma once

#include <functional>
#include <mutex>
#include <string>

#include "server/job_events.h"
#include "scenario/sweep_validation.h"
#include "sorter/v1/results.pb.h"
#include "sorter/v1/sorter_service.pb.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

struct SweepJobsOptions {
  std::string results_dir;                  // DIR/results: the children's files and the table
  std::string engine_version = "0.1.0";     // recorded in the table's provenance
  int max_points = scenario::kDefaultMaxSweepPoints;  // the grid limit (sorterd --max-sweep-points), >= 1
  // How a child's result file is read; tests substitute results they make up.
  std::function<Status(const std::string& path, v1::Results* out)> read_result;  // default: storage::ReadResultFile
};

class SweepJobs {
 public:
  // `store` and `events` must outlive this object.
  SweepJobs(storage::JobStore* store, JobEvents* events, SweepJobsOptions options);
  SweepJobs(const SweepJobs&) = delete;
  SweepJobs& operator=(const SweepJobs&) = delete;

  // CreateJob of a sweep. `request` passed ValidateCreateJobRequest. INVALID_ARGUMENT when
  // the grid is too large or a point is not a valid sorting job, RESOURCE_EXHAUSTED when
  // its points would take the tenant past max_queued_jobs (0 = no limit); nothing is
  // queued then. Points come from the result cache unless request.skip_cache.
  Status Create(const std::string& tenant, const v1::CreateJobRequest& request, storage::JobRecord* out,
                bool* created, int64_t max_queued_jobs = 0);

  // After a RetryJob of a parent or of a child: tells the watchers and finishes the parent
  // if nothing is left to run (a parent with no failed point, e.g. its table failed).
  void OnRetried(const storage::JobRecord& job);

  // A job changed after a terminal transition (worker complete/fail/cancel, lease expiry,
  // client cancel of a queued job). For a child: tells the parent's watchers and finishes
  // the parent if this was its last live child. Anything else: nothing. Errors are logged.
  void OnJobFinished(const std::string& job_id);

  // After JobStore::RequestCancel on a parent: tells the children's watchers and finishes
  // the parent if no child is running any more.
  void OnCancelRequested(const std::string& parent_id);

  // Startup: finishes every live parent whose children are all terminal. Returns how many.
  int ResumeAll();

  // Aggregates and finishes `parent_id` if it is a live parent whose children are all
  // terminal; otherwise changes nothing. *finished: whether this call finished it.
  Status TryFinish(const std::string& parent_id, bool* finished);

  // The table's file name in results_dir.
  static std::string TableFileName(const std::string& parent_id);

 private:
  Status Finish(const storage::JobRecord& parent, const std::vector<storage::JobRecord>& children, bool* finished);

  storage::JobStore* const store_;
  JobEvents* const events_;
  const SweepJobsOptions options_;
  std::mutex finish_mu_;  // serialises TryFinish
};

}  // namespace sorter::server
