// JobStore: the durable queue and record of every job.
//
// Contract (all implementations):
//  - Every mutating call is one transaction; when it returns OK the change is durable
//    (the SQLite store commits with synchronous=FULL before returning).
//  - Times are microseconds since the Unix epoch, passed in by the caller so that tests
//    control the clock.
//  - Tenancy: Get/List/RequestCancel/Retry/GetByRequestId take the caller's tenant; a job
//    of another tenant is NotFound, never "permission denied".
//  - Leases: LeaseNext hands the highest-priority, oldest QUEUED job whose not_before has
//    passed to a worker, skipping tenants at their running limit (LeaseLimits), moves it
//    to RUNNING, increments attempts and issues a fresh lease token (a fencing token).
//    Heartbeat/Complete/Fail/FailTransient/AcknowledgeCancel must present that token; a
//    stale token (the lease lapsed and the job was re-leased, or it finished) is
//    FailedPrecondition and changes nothing, so a late worker can never overwrite state
//    or results.
//  - Retries (docs/job-lifecycle.md), counted apart, limits and backoff from RetryPolicy:
//    ReclaimExpiredLeases counts a lapsed lease as a lost worker and returns the job to
//    QUEUED with not_before = now + backoff, or to DEAD_LETTER once lost_worker_attempts
//    reached the limit; FailTransient does the same with failed_run_attempts. Fail is a
//    permanent failure: FAILED at once. Retry queues a FAILED/DEAD_LETTER job again with
//    both counters reset (attempts keeps counting).
//  - Stops: RequestCancel (a client) and StopOverdue (the wall-time limit) set
//    cancel_requested on a RUNNING job; the worker's AcknowledgeCancel (or the lapse of
//    its lease) ends it CANCELLED, or FAILED for a wall-time stop (stop_reason). After a
//    wall-time stop, heartbeats no longer extend the lease.
//  - Create is atomic with its checks: idempotency (request_id), then the result cache
//    (use_cache: a SUCCEEDED job of the same tenant and result_hash makes the new job
//    SUCCEEDED at once with the same result file), then the tenant's max_queued_jobs,
//    then the insert, in one transaction, so concurrent creates never overshoot a quota.
//  - Sweeps (DESIGN.md §2 item 5): CreateWithChildren inserts a parent job and one child
//    per grid point in one transaction. A parent is never leased and holds no lease: it is
//    QUEUED until its first child is leased, then RUNNING, and it reaches a terminal state
//    only through FinishParent, once every child is terminal (the server aggregates the
//    children's results first; see server/sweep_jobs.h). A parent's progress is derived
//    when it is read: finished children / all children. RequestCancel of a parent cancels
//    its QUEUED children at once, asks its RUNNING children to stop, and marks the parent
//    cancel_requested; the parent itself ends in FinishParent. Children are served from
//    the result cache one by one.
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
  kDeadLetter = 6,  // terminal: the retries of one kind ran out (see RetryPolicy)
};
bool IsTerminal(JobState s);
const char* JobStateName(JobState s);  // "QUEUED", ..., "DEAD_LETTER"

// Why a RUNNING job with cancel_requested was asked to stop. Stored; never renumber.
enum class StopReason : int {
  kNone = 0,      // no stop requested, or a client's CancelJob: ends CANCELLED
  kWallTime = 1,  // StopOverdue: ends FAILED (the API reports DEADLINE_EXCEEDED)
};

// Limits and backoff of retries, passed by the server (sorterd flags) to the calls that
// retry, so a changed flag applies to every job at the next restart.
struct RetryPolicy {
  int max_lost_worker_attempts = 5;         // >= 1: leases that may lapse before DEAD_LETTER
  int max_failed_run_attempts = 3;          // >= 1: transient failures before DEAD_LETTER
  int64_t backoff_base_us = 10'000'000;     // >= 0: delay before the first retry
  int64_t max_backoff_us = 600'000'000;     // >= 0: the delay doubles per retry up to this
};
// The delay before retry n (n >= 1 of one kind): base * 2^(n-1), at most max_backoff_us.
int64_t RetryBackoffMicros(const RetryPolicy& policy, int n);

// Running-job limits applied by LeaseNext: a tenant with this many RUNNING jobs (sweep
// parents do not count) gets no further lease until one ends; its queued jobs wait.
struct LeaseLimits {
  std::map<std::string, int64_t> max_running_per_tenant;  // tenant -> limit (> 0); absent = none
};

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
  int attempts = 0;            // leases so far (every retry; Retry keeps it)
  int lost_worker_attempts = 0;   // leases that lapsed (since creation or the last Retry)
  int failed_run_attempts = 0;    // transient failures (since creation or the last Retry)
  int64_t not_before_us = 0;   // a QUEUED retry is not leased before this; 0 = at once
  int64_t attempt_start_us = 0;  // lease time of the current (or last) attempt
  int64_t max_wall_us = 0;     // wall-time limit of an attempt; 0 = the server default
  StopReason stop_reason = StopReason::kNone;
  std::string worker_id;       // holder of the current lease
  std::string lease_token;     // fencing token of the current lease
  int64_t lease_expire_us = 0;
  bool cancel_requested = false;
  int error_code = 0;          // Status::Code of a FAILED or DEAD_LETTER job (of a QUEUED
                               // retry: of its last failed run; 0 = none)
  std::string error_message;
  std::string result_file;     // file name inside the results folder once SUCCEEDED
                               // (a sweep parent: also once FAILED or CANCELLED)
  // Sweeps. A child's progress is its own; a parent's is derived on read (see above).
  std::string parent_id;       // a child: its parent's id; otherwise empty
  int point_index = -1;        // a child: its index in the parent's grid; otherwise -1
  int child_count = 0;         // a parent: its number of children (> 0); otherwise 0
  // Result cache: the hash of what determines the result (server/job_convert.h
  // ResultCacheKey; empty = not cacheable), and for a cache hit the id of the job that ran.
  std::string result_hash;
  std::string cached_from;
  // Retention (docs/job-lifecycle.md "Retention"): when result_file was removed (by the
  // server's retention or DeleteResults); 0 while it is stored. The row stays.
  int64_t results_removed_us = 0;
};

struct NewJob {
  std::string tenant;
  std::string request_id;
  std::string kind;
  std::string label;
  int priority = 0;
  std::string spec;
  int64_t max_wall_us = 0;     // >= 0; 0 = the server default
  std::string result_hash;     // empty: never served from nor serving the cache

  // Options of the Create call, not stored. For CreateWithChildren the parent's apply
  // (use_cache to each child, max_queued_jobs to all children together).
  bool use_cache = false;      // a hit makes the job SUCCEEDED at once (see the contract)
  // The tenant's quota: refuse with ResourceExhausted when its QUEUED jobs (sweep parents
  // do not count) plus the jobs this call queues would exceed it. 0 = no limit.
  int64_t max_queued_jobs = 0;
};

// A transition made by ReclaimExpiredLeases, for the server's notifications and metrics.
struct JobTransition {
  std::string id;
  JobState state = JobState::kQueued;  // the state the job moved to
  std::string kind;
  std::string parent_id;
  int64_t start_time_us = 0;           // first lease
  int64_t end_time_us = 0;             // 0 unless terminal
  int64_t not_before_us = 0;           // a retry: when it may be leased again
};

// A result file still stored, with what retention needs to judge it.
struct StoredResult {
  std::string result_file;
  std::string tenant;
  // The latest end of the jobs naming the file (a cache hit shares its source's file);
  // INT64_MAX while one of them has not ended.
  int64_t last_end_time_us = 0;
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
  // empty, returns the existing job with *created = false and changes nothing. With
  // job.use_cache, a SUCCEEDED job of the tenant with the same non-empty result_hash makes
  // the new one SUCCEEDED at once (cached_from = the job that ran, same result_file);
  // *created is true then too. Otherwise job.max_queued_jobs may refuse it
  // (ResourceExhausted, "quota max_queued_jobs of tenant T: limit L, in use U, this job
  // needs N more"); all of it in one transaction.
  virtual Status Create(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) = 0;
  virtual Status Get(const std::string& tenant, const std::string& id, JobRecord* out) = 0;
  // The tenant's job created with `request_id` (not empty); *found says whether there is one.
  virtual Status GetByRequestId(const std::string& tenant, const std::string& request_id, JobRecord* out,
                                bool* found) = 0;
  // For workers and the server's own bookkeeping: no tenant check.
  virtual Status GetById(const std::string& id, JobRecord* out) = 0;
  virtual Status List(const ListFilter& filter, ListPage* out) = 0;
  // QUEUED -> CANCELLED at once; RUNNING -> cancel_requested (the worker stops and
  // acknowledges); terminal jobs are returned unchanged.
  virtual Status RequestCancel(const std::string& tenant, const std::string& id, int64_t now_us,
                               JobRecord* out) = 0;
  // FAILED or DEAD_LETTER -> QUEUED with lost_worker_attempts, failed_run_attempts,
  // not_before, the error and any stop cleared (attempts kept). Other states:
  // FailedPrecondition naming the state. A parent re-queues its FAILED and DEAD_LETTER
  // children and goes back to QUEUED itself (when it has none, it is finishable at once:
  // the caller aggregates it again); a child of an ended parent reopens it (not when the
  // parent was cancelled: FailedPrecondition).
  virtual Status Retry(const std::string& tenant, const std::string& id, int64_t now_us, JobRecord* out) = 0;

  // *out is empty when no job is leasable (none queued, all waiting for their not_before,
  // or all of tenants at their running limit).
  virtual Status LeaseNext(const std::string& worker_id, int64_t lease_duration_us, int64_t now_us,
                           std::optional<JobRecord>* out, const LeaseLimits& limits = LeaseLimits()) = 0;
  // Extends the lease (not after a wall-time stop) and records progress.
  // *cancel_requested tells the worker to stop.
  virtual Status Heartbeat(const std::string& id, const std::string& lease_token, int stage,
                           const JobProgress& progress, int64_t lease_duration_us, int64_t now_us,
                           bool* cancel_requested) = 0;
  virtual Status Complete(const std::string& id, const std::string& lease_token,
                          const std::string& result_file, int64_t now_us) = 0;
  // A permanent failure: RUNNING -> FAILED with the error, never retried.
  virtual Status Fail(const std::string& id, const std::string& lease_token, int error_code,
                      const std::string& message, int64_t now_us) = 0;
  // A transient failure: failed_run_attempts + 1, then RUNNING -> QUEUED with not_before =
  // now + RetryBackoffMicros(policy, failed_run_attempts) and the error kept, or -> DEAD_LETTER
  // once failed_run_attempts reached policy.max_failed_run_attempts (the message says so and
  // keeps the error). A job asked to stop is not retried: FAILED with the error. *state (may
  // be null): the state the job moved to.
  virtual Status FailTransient(const std::string& id, const std::string& lease_token, int error_code,
                               const std::string& message, const RetryPolicy& policy, int64_t now_us,
                               JobState* state) = 0;
  // The worker stopped a job after cancel_requested: RUNNING -> CANCELLED, or -> FAILED
  // when the stop was for its wall-time limit (StopReason::kWallTime).
  virtual Status AcknowledgeCancel(const std::string& id, const std::string& lease_token,
                                   int64_t now_us) = 0;
  // RUNNING jobs whose lease lapsed: cancel requested -> CANCELLED (a wall-time stop:
  // FAILED); else a lost worker: lost_worker_attempts + 1 and QUEUED with backoff, or
  // DEAD_LETTER at policy.max_lost_worker_attempts. One transition per job, oldest first.
  virtual Status ReclaimExpiredLeases(const RetryPolicy& policy, int64_t now_us, std::vector<JobTransition>* out) = 0;
  // ReclaimExpiredLeases with the default RetryPolicy, returning the ids only.
  Status ExpireLeases(int64_t now_us, std::vector<std::string>* expired_ids);
  // Asks every RUNNING job past its wall-time limit to stop: the limit is max_wall_us, or
  // default_max_wall_us when that is 0 (0 too: no limit), counted from attempt_start_us.
  // Sets cancel_requested with StopReason::kWallTime and records the error the job will end
  // with (naming the limit). Jobs already asked to stop are left alone. *ids: those asked.
  virtual Status StopOverdue(int64_t default_max_wall_us, int64_t now_us, std::vector<std::string>* ids) = 0;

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
  // How many children of `parent_id` are not terminal (QUEUED or RUNNING): answered from
  // the (parent_id, state) index without reading any child's row, so that the server can
  // ask it whenever a point ends, at a cost independent of the sweep's size.
  virtual Status CountOpenChildren(const std::string& parent_id, int64_t* open) = 0;
  // Moves a parent to the terminal `state` with its error and result file, only while the
  // parent is not terminal and every child is. *finished says whether this call did it
  // (false: already terminal, or a child is still QUEUED/RUNNING); repeating it is harmless.
  virtual Status FinishParent(const std::string& id, JobState state, int error_code, const std::string& message,
                              const std::string& result_file, int64_t now_us, bool* finished) = 0;
  // Ids of parents that are not terminal although every child is, oldest first: the
  // aggregations a restarted server must finish.
  virtual Status ListFinishableParents(std::vector<std::string>* ids) = 0;

  // --- retention ------------------------------------------------------------------------
  // Result files no job has had removed whose every job naming them ended at or before
  // `ended_before_us`, the longest-ended first, at most `limit` (<= 0: all). With INT64_MAX
  // every stored file, of running jobs too (a sweep re-queued after it ended keeps its
  // table's name).
  virtual Status ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) = 0;
  // Records that `result_file` was removed: every job naming it gets results_removed_us =
  // now_us (and update_time_us) and loses its result_hash, so the result cache can never
  // serve the removed file; *job_ids (may be null) are those jobs. One transaction; jobs
  // already marked keep their time. A job that completes again later (a retried sweep's
  // table, a new attempt) clears the mark.
  virtual Status MarkResultRemoved(const std::string& result_file, int64_t now_us, std::vector<std::string>* job_ids) = 0;

  // --- observability --------------------------------------------------------------------
  // Number of jobs in each state over all tenants (the /metrics queue-depth gauges);
  // states with no job are absent.
  virtual Status CountByState(std::map<JobState, int64_t>* out) = 0;
};

// How OpenSqliteJobStore opens its file. The defaults are what the server uses.
struct SqliteStoreOptions {
  // The SQLite VFS to open the file through (a name registered with sqlite3_vfs_register);
  // empty = SQLite's default. The crash tests pass a fault-injecting one
  // (tests/storage/power_cut_vfs.h).
  std::string vfs_name;
  // TEST ONLY, never in the server: PRAGMA synchronous=OFF, so a commit returns before
  // anything is on disk and the durability contract above does NOT hold. It exists for the
  // negative control of the crash tests (CrashConsistency.WithoutFsyncAcknowledgedJobsAreLost),
  // which shows that they detect a store that does not fsync.
  bool unsafe_no_fsync = false;
};

// Opens (creating if needed) the SQLite store at `path` and migrates its schema to the
// current version. ":memory:" gives a private in-memory database (tests).
Status OpenSqliteJobStore(const std::string& path, std::unique_ptr<JobStore>* out);
Status OpenSqliteJobStore(const std::string& path, const SqliteStoreOptions& options,
                          std::unique_ptr<JobStore>* out);

}  // namespace sorter::storage
