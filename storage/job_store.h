// JobStore: the durable queue and record of every job.
//
// Contract (all implementations):
//  - Every mutating call is one transaction; when it returns OK the change is durable
//    (the SQLite store commits with synchronous=FULL before returning).
//  - Times are microseconds since the Unix epoch, passed in by the caller so that tests
//    control the clock.
//  - Tenancy: Get/List/RequestCancel take the caller's tenant; a job of another tenant is
//    NotFound, never "permission denied".
//  - Leases: LeaseNext hands the highest-priority, oldest QUEUED job to a worker, moves it
//    to RUNNING, increments attempts and issues a fresh lease token (a fencing token).
//    Heartbeat/Complete/Fail/AcknowledgeCancel must present that token; a stale token
//    (the lease lapsed and the job was re-leased, or it finished) is FailedPrecondition and
//    changes nothing, so a late worker can never overwrite state or results.
//  - ExpireLeases returns RUNNING jobs whose lease lapsed to QUEUED, or to FAILED once
//    attempts reached max_attempts.
//  - Sweeps (DESIGN.md §2 item 5): CreateWithChildren inserts a parent job and one child
//    per grid point in one transaction. A parent is never leased and holds no lease: it is
//    QUEUED until its first child is leased, then RUNNING, and it reaches a terminal state
//    only through FinishParent, once every child is terminal (the server aggregates the
//    children's results first; see server/sweep_jobs.h). A parent's progress is derived
//    when it is read: finished children / all children. RequestCancel of a parent cancels
//    its QUEUED children at once, asks its RUNNING children to stop, and marks the parent
//    cancel_requested; the parent itself ends in FinishParent.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "storage/status.h"

namespace sorter::storage {

// Numeric values are stored in the database and equal the proto enum values
// (sorter.v1.JobState); never renumber.
enum class JobState : int {
  kQueued = 1,
  kRunning = 2,
  kSucceeded = 3,
  kFailed = 4,
  kCancelled = 5,
};
bool IsTerminal(JobState s);
const char* JobStateName(JobState s);

struct JobProgress {
  double fraction = 0.0;       // 0..1 of the whole job
  std::string detail;          // human-readable position, e.g. "brick 1.30 m/s O.2"
  double eta_seconds = -1.0;   // estimated remaining wall time; < 0 when unknown
  int64_t step_index = 0;      // units of work done (e.g. optimiser stages)
  int64_t step_count = 0;      // units of work in total
};

struct JobRecord {
  std::string id;              // "j" + 16 hex digits, unique
  int64_t seq = 0;             // insertion order; the page-token key
  std::string tenant;
  std::string request_id;      // client's idempotency key; may be empty
  std::string kind;            // run kind ("adjustment"), for list filters
  std::string label;           // free text from the client
  int priority = 0;            // higher runs first
  std::string spec;            // the serialized JobSpec; opaque to storage
  JobState state = JobState::kQueued;
  int stage = 0;               // sorter.v1.JobStage value
  JobProgress progress;
  int64_t create_time_us = 0;
  int64_t start_time_us = 0;   // first lease; 0 until then
  int64_t end_time_us = 0;     // terminal transition; 0 until then
  int64_t update_time_us = 0;
  int attempts = 0;
  int max_attempts = 3;
  std::string worker_id;       // holder of the current lease
  std::string lease_token;     // fencing token of the current lease
  int64_t lease_expire_us = 0;
  bool cancel_requested = false;
  int error_code = 0;          // Status::Code of a FAILED job
  std::string error_message;
  std::string result_file;     // file name inside the results folder once SUCCEEDED
                               // (a sweep parent: also once FAILED or CANCELLED)
  // Sweeps. A child's progress is its own; a parent's is derived on read (see above).
  std::string parent_id;       // a child: its parent's id; otherwise empty
  int point_index = -1;        // a child: its index in the parent's grid; otherwise -1
  int child_count = 0;         // a parent: its number of children (> 0); otherwise 0
};

struct NewJob {
  std::string tenant;
  std::string request_id;
  std::string kind;
  std::string label;
  int priority = 0;
  std::string spec;
  int max_attempts = 3;
};

struct ListFilter {
  std::string tenant;                  // required
  std::optional<JobState> state;       // only jobs in this state
  std::string kind;                    // only this run kind; empty = all
  // Only the children of this parent; empty = every job, parents and children alike.
  std::string parent_id;
  int page_size = 50;                  // 1..1000
  int64_t after_seq = 0;               // continue after this seq (from a page token)
};

struct ListPage {
  std::vector<JobRecord> jobs;         // ascending seq
  int64_t next_after_seq = 0;          // 0 when this was the last page
};

class JobStore {
 public:
  virtual ~JobStore() = default;

  // Inserts a QUEUED job. If (tenant, request_id) already exists and request_id is not
  // empty, returns the existing job with *created = false and changes nothing.
  virtual Status Create(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) = 0;
  virtual Status Get(const std::string& tenant, const std::string& id, JobRecord* out) = 0;
  // For workers and the server's own bookkeeping: no tenant check.
  virtual Status GetById(const std::string& id, JobRecord* out) = 0;
  virtual Status List(const ListFilter& filter, ListPage* out) = 0;
  // QUEUED -> CANCELLED at once; RUNNING -> cancel_requested (the worker stops and
  // acknowledges); terminal jobs are returned unchanged.
  virtual Status RequestCancel(const std::string& tenant, const std::string& id, int64_t now_us,
                               JobRecord* out) = 0;

  // *out is empty when no job is queued.
  virtual Status LeaseNext(const std::string& worker_id, int64_t lease_duration_us, int64_t now_us,
                           std::optional<JobRecord>* out) = 0;
  // Extends the lease and records progress. *cancel_requested tells the worker to stop.
  virtual Status Heartbeat(const std::string& id, const std::string& lease_token, int stage,
                           const JobProgress& progress, int64_t lease_duration_us, int64_t now_us,
                           bool* cancel_requested) = 0;
  virtual Status Complete(const std::string& id, const std::string& lease_token,
                          const std::string& result_file, int64_t now_us) = 0;
  virtual Status Fail(const std::string& id, const std::string& lease_token, int error_code,
                      const std::string& message, int64_t now_us) = 0;
  // The worker stopped a job after cancel_requested: RUNNING -> CANCELLED.
  virtual Status AcknowledgeCancel(const std::string& id, const std::string& lease_token,
                                   int64_t now_us) = 0;
  virtual Status ExpireLeases(int64_t now_us, std::vector<std::string>* expired_ids) = 0;

  // --- sweeps ---------------------------------------------------------------------------
  // Inserts `parent` (QUEUED, child_count = children.size() >= 1) and its children
  // (QUEUED, point_index = position in `children`) in one transaction: either all rows
  // exist afterwards or none. The children take the parent's tenant and must have an empty
  // request_id; idempotency is the parent's: a repeated (tenant, request_id) returns the
  // existing job with *created = false and inserts nothing.
  virtual Status CreateWithChildren(const NewJob& parent, const std::vector<NewJob>& children, int64_t now_us,
                                    JobRecord* out, bool* created) = 0;
  // The children of `parent_id` in point order (no tenant check: server bookkeeping).
  virtual Status ListChildren(const std::string& parent_id, std::vector<JobRecord>* out) = 0;
  // Moves a parent to the terminal `state` with its error and result file, only while the
  // parent is not terminal and every child is. *finished says whether this call did it
  // (false: already terminal, or a child is still QUEUED/RUNNING); repeating it is harmless.
  virtual Status FinishParent(const std::string& id, JobState state, int error_code, const std::string& message,
                              const std::string& result_file, int64_t now_us, bool* finished) = 0;
  // Ids of parents that are not terminal although every child is, oldest first: the
  // aggregations a restarted server must finish.
  virtual Status ListFinishableParents(std::vector<std::string>* ids) = 0;

  // --- observability --------------------------------------------------------------------
  // Number of jobs in each state over all tenants (the /metrics queue-depth gauges);
  // states with no job are absent.
  virtual Status CountByState(std::map<JobState, int64_t>* out) = 0;
};

// Opens (creating if needed) the SQLite store at `path` and migrates its schema to the
// current version. ":memory:" gives a private in-memory database (tests).
Status OpenSqliteJobStore(const std::string& path, std::unique_ptr<JobStore>* out);

}  // namespace sorter::storage
