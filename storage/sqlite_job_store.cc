// SQLite implementation of JobStore. One connection guarded by one mutex: the store is
// shared by the server's request threads and its lease reaper, and SQLite serialises
// writers anyway, so a connection pool would buy nothing but lock contention.
#include <sqlite3.h>
#include <sys/random.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <string_view>
#include <unordered_map>

#include "storage/job_store.h"

namespace sorter::storage {

bool IsTerminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled ||
         s == JobState::kDeadLetter;
}

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued: return "QUEUED";
    case JobState::kRunning: return "RUNNING";
    case JobState::kSucceeded: return "SUCCEEDED";
    case JobState::kFailed: return "FAILED";
    case JobState::kCancelled: return "CANCELLED";
    case JobState::kDeadLetter: return "DEAD_LETTER";
  }
  return "UNKNOWN";
}

int64_t RetryBackoffMicros(const RetryPolicy& policy, int n) {
  if (n < 1 || policy.backoff_base_us <= 0 || policy.max_backoff_us <= 0) return 0;
  int64_t delay = policy.backoff_base_us;
  for (int i = 1; i < n && delay < policy.max_backoff_us; ++i) {
    delay = delay > std::numeric_limits<int64_t>::max() / 2 ? std::numeric_limits<int64_t>::max() : delay * 2;
  }
  return std::min(delay, policy.max_backoff_us);
}

Status JobStore::ExpireLeases(int64_t now_us, std::vector<std::string>* expired_ids) {
  std::vector<JobTransition> transitions;
  Status s = ReclaimExpiredLeases(RetryPolicy{}, now_us, &transitions);
  if (expired_ids != nullptr) {
    expired_ids->clear();
    for (JobTransition& t : transitions) expired_ids->push_back(std::move(t.id));
  }
  return s;
}

namespace {

// sorter.v1.JobStage values the store sets itself.
constexpr int kStagePreparing = 2;  // a freshly leased job, until the worker's first heartbeat
constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;
// The Status code recorded for a lost worker and for a wall-time stop (DEADLINE_EXCEEDED
// has no Status code; grpc_status.h maps it to Unavailable, and the API reports a
// wall-time failure as DEADLINE_EXCEEDED from stop_reason).
constexpr int kLostCode = static_cast<int>(Status::Code::kUnavailable);

// Append only. An applied migration is never edited: databases in the field already ran
// it, and the version number is all that records what they ran.
constexpr std::array<std::string_view, 3> kMigrations = {
    // 1: the jobs table.
    R"sql(
CREATE TABLE jobs (
  seq                  INTEGER PRIMARY KEY AUTOINCREMENT,
  id                   TEXT    NOT NULL UNIQUE,
  tenant               TEXT    NOT NULL CHECK (tenant <> ''),
  request_id           TEXT    NOT NULL DEFAULT '',
  kind                 TEXT    NOT NULL DEFAULT '',
  label                TEXT    NOT NULL DEFAULT '',
  priority             INTEGER NOT NULL DEFAULT 0,
  spec                 BLOB    NOT NULL,
  state                INTEGER NOT NULL CHECK (state BETWEEN 1 AND 5),
  stage                INTEGER NOT NULL DEFAULT 0,
  progress_fraction    REAL    NOT NULL DEFAULT 0,
  progress_detail      TEXT    NOT NULL DEFAULT '',
  progress_eta_seconds REAL    NOT NULL DEFAULT -1,
  progress_step_index  INTEGER NOT NULL DEFAULT 0,
  progress_step_count  INTEGER NOT NULL DEFAULT 0,
  create_time_us       INTEGER NOT NULL,
  start_time_us        INTEGER NOT NULL DEFAULT 0,
  end_time_us          INTEGER NOT NULL DEFAULT 0,
  update_time_us       INTEGER NOT NULL,
  attempts             INTEGER NOT NULL DEFAULT 0,
  max_attempts         INTEGER NOT NULL CHECK (max_attempts >= 1),
  worker_id            TEXT    NOT NULL DEFAULT '',
  lease_token          TEXT    NOT NULL DEFAULT '',
  lease_expire_us      INTEGER NOT NULL DEFAULT 0,
  cancel_requested     INTEGER NOT NULL DEFAULT 0,
  error_code           INTEGER NOT NULL DEFAULT 0,
  error_message        TEXT    NOT NULL DEFAULT '',
  result_file          TEXT    NOT NULL DEFAULT ''
);
CREATE UNIQUE INDEX jobs_tenant_request ON jobs (tenant, request_id) WHERE request_id <> '';
CREATE INDEX jobs_queue ON jobs (state, priority DESC, seq);
CREATE INDEX jobs_tenant_seq ON jobs (tenant, seq);
)sql",
    // 2: sweeps, a parent job with one child job per grid point.
    R"sql(
ALTER TABLE jobs ADD COLUMN parent_id   TEXT    NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN point_index INTEGER NOT NULL DEFAULT -1;
ALTER TABLE jobs ADD COLUMN child_count INTEGER NOT NULL DEFAULT 0 CHECK (child_count >= 0);
CREATE INDEX jobs_parent ON jobs (parent_id, state);
)sql",
    // 3: the job lifecycle (docs/job-lifecycle.md): retries counted apart with backoff,
    // the DEAD_LETTER state (6), wall-time limits, the result cache. SQLite cannot change
    // the CHECK on `state` in place, so the table is rebuilt (SQLite's documented
    // create-copy-drop-rename procedure, inside the migration's transaction; no view,
    // trigger or foreign key refers to it). max_attempts goes: retry limits are the
    // server's (RetryPolicy). Rows keep their seq, so page tokens stay valid; a live row's
    // lapsed leases so far become its lost_worker_attempts, and a running row's attempt is
    // taken to start at its last update (a wall-time limit never stops it early).
    R"sql(
CREATE TABLE jobs_v3 (
  seq                  INTEGER PRIMARY KEY AUTOINCREMENT,
  id                   TEXT    NOT NULL UNIQUE,
  tenant               TEXT    NOT NULL CHECK (tenant <> ''),
  request_id           TEXT    NOT NULL DEFAULT '',
  kind                 TEXT    NOT NULL DEFAULT '',
  label                TEXT    NOT NULL DEFAULT '',
  priority             INTEGER NOT NULL DEFAULT 0,
  spec                 BLOB    NOT NULL,
  state                INTEGER NOT NULL CHECK (state BETWEEN 1 AND 6),
  stage                INTEGER NOT NULL DEFAULT 0,
  progress_fraction    REAL    NOT NULL DEFAULT 0,
  progress_detail      TEXT    NOT NULL DEFAULT '',
  progress_eta_seconds REAL    NOT NULL DEFAULT -1,
  progress_step_index  INTEGER NOT NULL DEFAULT 0,
  progress_step_count  INTEGER NOT NULL DEFAULT 0,
  create_time_us       INTEGER NOT NULL,
  start_time_us        INTEGER NOT NULL DEFAULT 0,
  end_time_us          INTEGER NOT NULL DEFAULT 0,
  update_time_us       INTEGER NOT NULL,
  attempts             INTEGER NOT NULL DEFAULT 0,
  worker_id            TEXT    NOT NULL DEFAULT '',
  lease_token          TEXT    NOT NULL DEFAULT '',
  lease_expire_us      INTEGER NOT NULL DEFAULT 0,
  cancel_requested     INTEGER NOT NULL DEFAULT 0,
  error_code           INTEGER NOT NULL DEFAULT 0,
  error_message        TEXT    NOT NULL DEFAULT '',
  result_file          TEXT    NOT NULL DEFAULT '',
  parent_id            TEXT    NOT NULL DEFAULT '',
  point_index          INTEGER NOT NULL DEFAULT -1,
  child_count          INTEGER NOT NULL DEFAULT 0 CHECK (child_count >= 0),
  lost_worker_attempts INTEGER NOT NULL DEFAULT 0 CHECK (lost_worker_attempts >= 0),
  failed_run_attempts  INTEGER NOT NULL DEFAULT 0 CHECK (failed_run_attempts >= 0),
  not_before_us        INTEGER NOT NULL DEFAULT 0,
  attempt_start_us     INTEGER NOT NULL DEFAULT 0,
  max_wall_us          INTEGER NOT NULL DEFAULT 0 CHECK (max_wall_us >= 0),
  stop_reason          INTEGER NOT NULL DEFAULT 0,
  result_hash          TEXT    NOT NULL DEFAULT '',
  cached_from          TEXT    NOT NULL DEFAULT ''
);
INSERT INTO jobs_v3 (seq, id, tenant, request_id, kind, label, priority, spec, state, stage,
  progress_fraction, progress_detail, progress_eta_seconds, progress_step_index, progress_step_count,
  create_time_us, start_time_us, end_time_us, update_time_us, attempts, worker_id, lease_token,
  lease_expire_us, cancel_requested, error_code, error_message, result_file, parent_id, point_index,
  child_count, lost_worker_attempts, attempt_start_us)
SELECT seq, id, tenant, request_id, kind, label, priority, spec, state, stage,
  progress_fraction, progress_detail, progress_eta_seconds, progress_step_index, progress_step_count,
  create_time_us, start_time_us, end_time_us, update_time_us, attempts, worker_id, lease_token,
  lease_expire_us, cancel_requested, error_code, error_message, result_file, parent_id, point_index,
  child_count,
  CASE WHEN state = 1 THEN attempts WHEN state = 2 THEN MAX(attempts - 1, 0) ELSE 0 END,
  CASE WHEN state = 2 THEN update_time_us ELSE 0 END
FROM jobs ORDER BY seq;
DROP TABLE jobs;
ALTER TABLE jobs_v3 RENAME TO jobs;
CREATE UNIQUE INDEX jobs_tenant_request ON jobs (tenant, request_id) WHERE request_id <> '';
CREATE INDEX jobs_queue ON jobs (state, priority DESC, seq);
CREATE INDEX jobs_tenant_seq ON jobs (tenant, seq);
CREATE INDEX jobs_parent ON jobs (parent_id, state);
CREATE INDEX jobs_tenant_state ON jobs (tenant, state);
-- Only rows that can serve the cache: every create looks here, and the unfinished or failed
-- jobs of a popular scenario must not be scanned each time.
CREATE INDEX jobs_result_cache ON jobs (tenant, result_hash)
  WHERE result_hash <> '' AND state = 3 AND child_count = 0 AND result_file <> '';
)sql",
};

// Column order must match ReadRecord(). The last column is a parent's finished children,
// counted at read time so that a parent's progress can never disagree with its children.
#define JOB_COLUMNS                                                                       \
  "id, seq, tenant, request_id, kind, label, priority, spec, state, stage, "              \
  "progress_fraction, progress_detail, progress_eta_seconds, progress_step_index, "       \
  "progress_step_count, create_time_us, start_time_us, end_time_us, update_time_us, "     \
  "attempts, lost_worker_attempts, failed_run_attempts, not_before_us, attempt_start_us, " \
  "max_wall_us, stop_reason, worker_id, lease_token, lease_expire_us, cancel_requested, "  \
  "error_code, error_message, result_file, parent_id, point_index, child_count, "         \
  "result_hash, cached_from, "                                                            \
  "CASE WHEN child_count > 0 THEN (SELECT COUNT(*) FROM jobs AS c "                       \
  "WHERE c.parent_id = jobs.id AND c.state >= 3) ELSE 0 END"

constexpr const char* kSelectById = "SELECT " JOB_COLUMNS " FROM jobs WHERE id = ?1";
constexpr const char* kSelectByTenantId =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE id = ?1 AND tenant = ?2";
constexpr const char* kSelectByRequest =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE tenant = ?1 AND request_id = ?2 AND request_id <> ''";
// One statement for every filter combination: NULL / '' disable a filter, so there is
// never a reason to splice anything into the SQL text.
constexpr const char* kSelectPage = "SELECT " JOB_COLUMNS
                                    " FROM jobs WHERE tenant = ?1 AND seq > ?2"
                                    " AND (?3 IS NULL OR state = ?3) AND (?4 = '' OR kind = ?4)"
                                    " AND (?6 = '' OR parent_id = ?6)"
                                    " ORDER BY seq ASC LIMIT ?5";
constexpr const char* kInsert =
    "INSERT INTO jobs (id, tenant, request_id, kind, label, priority, spec, state, "
    "create_time_us, update_time_us, parent_id, point_index, child_count, max_wall_us, result_hash) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, 1, ?8, ?8, ?9, ?10, ?11, ?12, ?13)";
// Result cache. The newest SUCCEEDED job of the tenant with the hash (never a parent).
constexpr const char* kSelectCacheSource =
    "SELECT id, result_file, cached_from FROM jobs WHERE tenant = ?1 AND result_hash = ?2 "
    "AND result_hash <> '' AND state = 3 AND child_count = 0 AND result_file <> '' "
    "ORDER BY seq DESC LIMIT 1";
// A hit is inserted like any job, then finished here in the same transaction.
constexpr const char* kMarkCached =
    "UPDATE jobs SET state = 3, stage = 5, progress_fraction = 1, result_file = ?2, cached_from = ?3, "
    "end_time_us = ?4, update_time_us = ?4 WHERE id = ?1 AND state = 1";
// Quotas: queued work of a tenant (parents are bookkeeping, not work).
constexpr const char* kCountQueued =
    "SELECT COUNT(*) FROM jobs WHERE tenant = ?1 AND state = 1 AND child_count = 0";
constexpr const char* kCountRunningByTenant =
    "SELECT tenant, COUNT(*) FROM jobs WHERE state = 2 AND child_count = 0 GROUP BY tenant";
constexpr const char* kCancelQueued =
    "UPDATE jobs SET state = 5, cancel_requested = 1, end_time_us = ?2, update_time_us = ?2 "
    "WHERE id = ?1 AND state = 1";
constexpr const char* kCancelRunning =
    "UPDATE jobs SET cancel_requested = 1, update_time_us = ?2 WHERE id = ?1 AND state = 2";
// Parents are bookkeeping rows: workers run their children, never them. A retry waits for
// its not_before; ?2 is a JSON array of the tenants at their running limit.
constexpr const char* kNextQueued =
    "SELECT id, parent_id FROM jobs WHERE state = 1 AND child_count = 0 AND not_before_us <= ?1 "
    "AND tenant NOT IN (SELECT value FROM json_each(?2)) "
    "ORDER BY priority DESC, seq ASC LIMIT 1";
// A new attempt starts from scratch, so the previous attempt's progress is dropped. The
// error of the previous attempt stays (the last error of a job that fails again).
constexpr const char* kLease =
    "UPDATE jobs SET state = 2, worker_id = ?2, lease_token = ?3, lease_expire_us = ?4, "
    "attempts = attempts + 1, start_time_us = CASE WHEN start_time_us = 0 THEN ?5 ELSE "
    "start_time_us END, attempt_start_us = ?5, not_before_us = 0, update_time_us = ?5, stage = ?6, "
    "progress_fraction = 0, progress_detail = '', progress_eta_seconds = -1, "
    "progress_step_index = 0, progress_step_count = 0 "
    "WHERE id = ?1 AND state = 1";
// After a wall-time stop or a client's cancel the lease runs out instead of being
// extended: a worker that keeps heartbeating but never stops (stuck in I/O, say) still ends
// within one lease, its grace, and ExpireLeases then ends the job CANCELLED (or FAILED for
// a wall-time stop).
constexpr const char* kHeartbeat =
    "UPDATE jobs SET stage = ?3, progress_fraction = ?4, progress_detail = ?5, "
    "progress_eta_seconds = ?6, progress_step_index = ?7, progress_step_count = ?8, "
    "lease_expire_us = CASE WHEN stop_reason = 1 OR cancel_requested = 1 THEN lease_expire_us ELSE ?9 END, "
    "update_time_us = ?10 "
    "WHERE id = ?1 AND lease_token = ?2 AND state = 2 "
    "RETURNING cancel_requested";
// Terminal transitions drop the token (so it can never match again) but keep worker_id as
// the record of who ran the last attempt.
constexpr const char* kComplete =
    "UPDATE jobs SET state = 3, result_file = ?3, progress_fraction = 1, end_time_us = ?4, "
    "update_time_us = ?4, lease_token = '', lease_expire_us = 0, error_code = 0, error_message = '', "
    "stop_reason = 0 WHERE id = ?1 AND lease_token = ?2 AND state = 2";
// The worker's own error replaces a pending wall-time stop's.
constexpr const char* kFail =
    "UPDATE jobs SET state = 4, error_code = ?3, error_message = ?4, end_time_us = ?5, "
    "update_time_us = ?5, lease_token = '', lease_expire_us = 0, stop_reason = 0 "
    "WHERE id = ?1 AND lease_token = ?2 AND state = 2";
constexpr const char* kSelectLeaseHolder =
    "SELECT failed_run_attempts, cancel_requested FROM jobs WHERE id = ?1 AND lease_token = ?2 AND state = 2";
constexpr const char* kFailToQueued =
    "UPDATE jobs SET state = 1, failed_run_attempts = ?2, error_code = ?3, error_message = ?4, "
    "not_before_us = ?5, update_time_us = ?6, worker_id = '', lease_token = '', lease_expire_us = 0 "
    "WHERE id = ?1 AND state = 2";
constexpr const char* kFailToDeadLetter =
    "UPDATE jobs SET state = 6, failed_run_attempts = ?2, error_code = ?3, error_message = ?4, "
    "end_time_us = ?5, update_time_us = ?5, lease_token = '', lease_expire_us = 0 WHERE id = ?1 AND state = 2";
// A wall-time stop ends FAILED with the error StopOverdue recorded; a client's cancel ends
// CANCELLED.
constexpr const char* kAckCancel =
    "UPDATE jobs SET state = CASE WHEN stop_reason = 1 THEN 4 ELSE 5 END, "
    "error_code = CASE WHEN stop_reason = 1 THEN error_code ELSE 0 END, "
    "error_message = CASE WHEN stop_reason = 1 THEN error_message ELSE '' END, "
    "end_time_us = ?3, update_time_us = ?3, lease_token = '', "
    "lease_expire_us = 0 WHERE id = ?1 AND lease_token = ?2 AND state = 2";
// Served by the jobs_parent index (parent_id, state) alone.
constexpr const char* kCountOpenChildren = "SELECT COUNT(*) FROM jobs WHERE parent_id = ?1 AND state IN (1, 2)";
// A RUNNING parent holds no lease (lease_expire_us = 0): it must not look expired.
constexpr const char* kSelectExpired =
    "SELECT id, lost_worker_attempts, cancel_requested, stop_reason, error_message, kind, parent_id, "
    "start_time_us FROM jobs WHERE state = 2 AND child_count = 0 AND lease_expire_us < ?1 ORDER BY seq ASC";
constexpr const char* kExpireToQueued =
    "UPDATE jobs SET state = 1, lost_worker_attempts = ?3, not_before_us = ?4, worker_id = '', "
    "lease_token = '', lease_expire_us = 0, update_time_us = ?2 WHERE id = ?1 AND state = 2";
constexpr const char* kExpireToDeadLetter =
    "UPDATE jobs SET state = 6, lost_worker_attempts = ?3, error_code = ?4, error_message = ?5, "
    "end_time_us = ?2, update_time_us = ?2, lease_token = '', lease_expire_us = 0 WHERE id = ?1 AND state = 2";
constexpr const char* kExpireToCancelled =
    "UPDATE jobs SET state = CASE WHEN stop_reason = 1 THEN 4 ELSE 5 END, "
    "error_code = CASE WHEN stop_reason = 1 THEN error_code ELSE 0 END, "
    "error_message = CASE WHEN stop_reason = 1 THEN error_message ELSE '' END, "
    "end_time_us = ?2, update_time_us = ?2, lease_token = '', "
    "lease_expire_us = 0 WHERE id = ?1 AND state = 2";
// Wall-time limits: running jobs past max_wall_us (or the default ?2 when it is 0) since
// their attempt started, not yet asked to stop.
constexpr const char* kSelectOverdue =
    "SELECT id, max_wall_us FROM jobs WHERE state = 2 AND child_count = 0 AND cancel_requested = 0 "
    "AND (max_wall_us > 0 OR ?2 > 0) "
    "AND attempt_start_us + (CASE WHEN max_wall_us > 0 THEN max_wall_us ELSE ?2 END) < ?1 ORDER BY seq ASC";
constexpr const char* kStopOverdue =
    "UPDATE jobs SET cancel_requested = 1, stop_reason = 1, error_code = ?2, error_message = ?3, "
    "update_time_us = ?4 WHERE id = ?1 AND state = 2 AND cancel_requested = 0";
// Retry: FAILED or DEAD_LETTER -> QUEUED with a clean slate but the attempts.
constexpr const char* kRequeue =
    "UPDATE jobs SET state = 1, lost_worker_attempts = 0, failed_run_attempts = 0, not_before_us = 0, "
    "error_code = 0, error_message = '', cancel_requested = 0, stop_reason = 0, end_time_us = 0, "
    "result_file = '', worker_id = '', lease_token = '', lease_expire_us = 0, progress_fraction = 0, "
    "progress_detail = '', progress_eta_seconds = -1, progress_step_index = 0, progress_step_count = 0, "
    "update_time_us = ?2 WHERE id = ?1 AND state IN (4, 6)";
constexpr const char* kRequeueChildren =
    "UPDATE jobs SET state = 1, lost_worker_attempts = 0, failed_run_attempts = 0, not_before_us = 0, "
    "error_code = 0, error_message = '', cancel_requested = 0, stop_reason = 0, end_time_us = 0, "
    "result_file = '', worker_id = '', lease_token = '', lease_expire_us = 0, progress_fraction = 0, "
    "progress_detail = '', progress_eta_seconds = -1, progress_step_index = 0, progress_step_count = 0, "
    "update_time_us = ?2 WHERE parent_id = ?1 AND state IN (4, 6)";
// An ended parent back to live: QUEUED (its next child lease makes it RUNNING again).
constexpr const char* kReopenParent =
    "UPDATE jobs SET state = 1, error_code = 0, error_message = '', result_file = '', end_time_us = 0, "
    "stage = 1, update_time_us = ?2 WHERE id = ?1 AND child_count > 0 AND state IN (3, 4, 6)";
constexpr const char* kSelectState = "SELECT state FROM jobs WHERE id = ?1";
constexpr const char* kCountByState = "SELECT state, COUNT(*) FROM jobs GROUP BY state";

// Sweeps.
constexpr const char* kSelectChildren =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE parent_id = ?1 ORDER BY point_index ASC";
// The first lease of any child starts the parent.
constexpr const char* kStartParent =
    "UPDATE jobs SET state = 2, stage = 3, start_time_us = CASE WHEN start_time_us = 0 THEN ?2 "
    "ELSE start_time_us END, update_time_us = ?2 WHERE id = ?1 AND state = 1 AND child_count > 0";
constexpr const char* kCancelQueuedChildren =
    "UPDATE jobs SET state = 5, cancel_requested = 1, end_time_us = ?2, update_time_us = ?2 "
    "WHERE parent_id = ?1 AND state = 1";
constexpr const char* kCancelRunningChildren =
    "UPDATE jobs SET cancel_requested = 1, update_time_us = ?2 WHERE parent_id = ?1 AND state = 2";
constexpr const char* kCancelParent =
    "UPDATE jobs SET cancel_requested = 1, update_time_us = ?2 WHERE id = ?1 AND state IN (1, 2)";
constexpr const char* kFinishParent =
    "UPDATE jobs SET state = ?2, error_code = ?3, error_message = ?4, result_file = ?5, "
    "stage = 5, end_time_us = ?6, update_time_us = ?6 "
    "WHERE id = ?1 AND child_count > 0 AND state IN (1, 2) AND NOT EXISTS "
    "(SELECT 1 FROM jobs AS c WHERE c.parent_id = ?1 AND c.state IN (1, 2))";
constexpr const char* kSelectFinishableParents =
    "SELECT p.id FROM jobs AS p WHERE p.child_count > 0 AND p.state IN (1, 2) AND NOT EXISTS "
    "(SELECT 1 FROM jobs AS c WHERE c.parent_id = p.id AND c.state IN (1, 2)) ORDER BY p.seq ASC";

// Seconds for messages: "90", "1.5", "0.25".
std::string SecondsText(int64_t us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(us) * 1e-6);
  return buf;
}

// A JSON array of strings, for json_each() (tenant names are plain, but escape anyway).
std::string JsonStringArray(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    out += '"';
    for (const char c : items[i]) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        out += esc;
      } else {
        out += c;
      }
    }
    out += '"';
  }
  return out + "]";
}

Status SqliteError(sqlite3* db, int rc, std::string_view what) {
  std::string msg = "sqlite: ";
  msg += what;
  msg += ": ";
  // sqlite3_errmsg describes the most recent failure on the connection, which for a
  // failed open/prepare/step is the one at hand; errstr is the fallback without a handle.
  msg += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  const int primary = rc & 0xff;
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) return Status::Corruption(msg);
  return Status::IoError(msg);
}

int64_t WallClockMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string ColumnText(sqlite3_stmt* st, int col) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st, col));
  if (p == nullptr) return {};
  return std::string(p, static_cast<size_t>(sqlite3_column_bytes(st, col)));
}

std::string ColumnBlob(sqlite3_stmt* st, int col) {
  // column_blob returns NULL for a zero-length blob.
  const auto* p = static_cast<const char*>(sqlite3_column_blob(st, col));
  if (p == nullptr) return {};
  return std::string(p, static_cast<size_t>(sqlite3_column_bytes(st, col)));
}

void ReadRecord(sqlite3_stmt* st, JobRecord* r) {
  int c = 0;
  r->id = ColumnText(st, c++);
  r->seq = sqlite3_column_int64(st, c++);
  r->tenant = ColumnText(st, c++);
  r->request_id = ColumnText(st, c++);
  r->kind = ColumnText(st, c++);
  r->label = ColumnText(st, c++);
  r->priority = sqlite3_column_int(st, c++);
  r->spec = ColumnBlob(st, c++);
  r->state = static_cast<JobState>(sqlite3_column_int(st, c++));
  r->stage = sqlite3_column_int(st, c++);
  r->progress.fraction = sqlite3_column_double(st, c++);
  r->progress.detail = ColumnText(st, c++);
  r->progress.eta_seconds = sqlite3_column_double(st, c++);
  r->progress.step_index = sqlite3_column_int64(st, c++);
  r->progress.step_count = sqlite3_column_int64(st, c++);
  r->create_time_us = sqlite3_column_int64(st, c++);
  r->start_time_us = sqlite3_column_int64(st, c++);
  r->end_time_us = sqlite3_column_int64(st, c++);
  r->update_time_us = sqlite3_column_int64(st, c++);
  r->attempts = sqlite3_column_int(st, c++);
  r->lost_worker_attempts = sqlite3_column_int(st, c++);
  r->failed_run_attempts = sqlite3_column_int(st, c++);
  r->not_before_us = sqlite3_column_int64(st, c++);
  r->attempt_start_us = sqlite3_column_int64(st, c++);
  r->max_wall_us = sqlite3_column_int64(st, c++);
  r->stop_reason = static_cast<StopReason>(sqlite3_column_int(st, c++));
  r->worker_id = ColumnText(st, c++);
  r->lease_token = ColumnText(st, c++);
  r->lease_expire_us = sqlite3_column_int64(st, c++);
  r->cancel_requested = sqlite3_column_int(st, c++) != 0;
  r->error_code = sqlite3_column_int(st, c++);
  r->error_message = ColumnText(st, c++);
  r->result_file = ColumnText(st, c++);
  r->parent_id = ColumnText(st, c++);
  r->point_index = sqlite3_column_int(st, c++);
  r->child_count = sqlite3_column_int(st, c++);
  r->result_hash = ColumnText(st, c++);
  r->cached_from = ColumnText(st, c++);
  const int64_t children_done = sqlite3_column_int64(st, c++);
  if (r->child_count > 0) {
    // A parent reports no progress of its own (it never heartbeats): its progress is its
    // children's, counted by the query.
    r->progress.step_index = children_done;
    r->progress.step_count = r->child_count;
    r->progress.fraction = static_cast<double>(children_done) / r->child_count;
    r->progress.detail = std::to_string(children_done) + "/" + std::to_string(r->child_count) + " points done";
    r->progress.eta_seconds = -1.0;
  }
}

// A cached statement in use. Resetting on scope exit matters: a statement left mid-step
// keeps a read transaction open, which in WAL mode pins the WAL and blocks checkpoints.
class Stmt {
 public:
  explicit Stmt(sqlite3_stmt* st) : st_(st) {}
  ~Stmt() {
    if (st_ != nullptr) {
      sqlite3_reset(st_);
      sqlite3_clear_bindings(st_);
    }
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  void Bind(int i, std::string_view v) {
    sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void BindBlob(int i, std::string_view v) {
    // A non-null pointer with size 0 binds an empty blob, not NULL (spec is NOT NULL).
    static const char kEmpty = 0;
    sqlite3_bind_blob(st_, i, v.empty() ? &kEmpty : v.data(), static_cast<int>(v.size()),
                      SQLITE_TRANSIENT);
  }
  void Bind(int i, int64_t v) { sqlite3_bind_int64(st_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int(st_, i, v); }
  void Bind(int i, double v) { sqlite3_bind_double(st_, i, v); }
  void BindNull(int i) { sqlite3_bind_null(st_, i); }

  // SQLITE_ROW, SQLITE_DONE or an error code.
  int Step() { return sqlite3_step(st_); }
  sqlite3_stmt* get() const { return st_; }

 private:
  sqlite3_stmt* st_;
};

// `bytes` bytes from the kernel's CSPRNG (getrandom(2)) as 2*bytes lowercase hex digits.
// Job ids and lease tokens come from here: a lease token is a fencing token and a job id
// the handle of a job, so neither may be guessable from others seen before, which the
// outputs of a seeded PRNG (mt19937_64: 312 of them) would be.
Status RandomHex(size_t bytes, std::string* out) {
  unsigned char buf[64];
  if (bytes > sizeof buf) return Status::Internal("RandomHex: at most 64 bytes at a time");
  size_t filled = 0;
  while (filled < bytes) {
    // Blocks only until the kernel's pool is initialised at boot; short reads and EINTR
    // (a signal while blocked there) are retried.
    const ssize_t n = getrandom(buf + filled, bytes - filled, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::Internal(std::string("getrandom: ") + std::strerror(errno));
    }
    filled += static_cast<size_t>(n);
  }
  static constexpr char kDigits[] = "0123456789abcdef";
  out->clear();
  out->reserve(2 * bytes);
  for (size_t i = 0; i < bytes; ++i) {
    out->push_back(kDigits[buf[i] >> 4]);
    out->push_back(kDigits[buf[i] & 0xf]);
  }
  return Status::Ok();
}

class SqliteJobStore final : public JobStore {
 public:
  ~SqliteJobStore() override {
    for (auto& [sql, st] : cache_) sqlite3_finalize(st);
    // close_v2 so that a leaked statement cannot keep the handle (and the file) open.
    if (db_ != nullptr) sqlite3_close_v2(db_);
  }

  Status Open(const std::string& path, const SqliteStoreOptions& options) {
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    path_ = path;
    int rc = sqlite3_open_v2(path.c_str(), &db_, flags,
                             options.vfs_name.empty() ? nullptr : options.vfs_name.c_str());
    if (rc != SQLITE_OK) return Err(rc, "open");
    sqlite3_extended_result_codes(db_, 1);
    // Before anything else touches the file, so that even the journal-mode switch waits
    // for another process instead of failing with SQLITE_BUSY.
    sqlite3_busy_timeout(db_, 5000);

    std::string mode;
    if (Status s = QueryText("PRAGMA journal_mode=WAL", &mode); !s.ok()) return s;
    if (mode != "wal" && path != ":memory:" && !path.empty()) {
      return Status::IoError("sqlite: " + path + ": cannot enable WAL journal (got '" + mode +
                             "')");
    }
    const char* synchronous = options.unsafe_no_fsync ? "PRAGMA synchronous=OFF" : "PRAGMA synchronous=FULL";
    for (const char* pragma : {synchronous, "PRAGMA foreign_keys=ON"}) {
      if (Status s = ExecScript(pragma); !s.ok()) return s;
    }
    return Migrate();
  }

  // Group commit. Every acknowledged create must be on disk (synchronous=FULL: each COMMIT
  // is an fdatasync of the WAL, ~0.5 ms here), and the store has one writer, so one
  // transaction per create caps CreateJob at ~1/(SQL + fsync) whatever the number of
  // clients (about 1,100/s measured, p99 45 ms with 16 clients). Instead, creates that
  // arrive while a commit is in flight wait; the first of them to run next takes every
  // waiting create into ONE transaction, each inside its own savepoint (a create refused
  // by its quota or a bad row rolls back only itself), and one COMMIT answers them all.
  // No caller is answered before the commit that covers its row, so durability is
  // unchanged; idempotency, the cache and the quota are checked inside the transaction,
  // in arrival order, so a batch behaves exactly like the same creates one after another.
  Status Create(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) override {
    if (job.tenant.empty()) return Status::InvalidArgument("tenant is required");
    if (Status s = CheckNewJob(job, ""); !s.ok()) return s;
    PendingCreate me{&job, now_us, out};
    std::unique_lock lock(batch_mu_);
    pending_creates_.push_back(&me);
    while (!me.done) {
      if (batch_running_) {
        batch_cv_.wait(lock);
        continue;
      }
      batch_running_ = true;
      std::vector<PendingCreate*> batch;
      batch.swap(pending_creates_);
      lock.unlock();
      RunCreateBatch(batch);
      lock.lock();
      for (PendingCreate* p : batch) p->done = true;
      batch_running_ = false;
      batch_cv_.notify_all();
    }
    if (me.status.ok() && created != nullptr) *created = me.created;
    return me.status;
  }

  Status CreateWithChildren(const NewJob& parent, const std::vector<NewJob>& children, int64_t now_us,
                            JobRecord* out, bool* created) override {
    if (parent.tenant.empty()) return Status::InvalidArgument("tenant is required");
    if (children.empty()) return Status::InvalidArgument("a parent job needs at least one child");
    if (children.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
      return Status::InvalidArgument("too many children");
    }
    if (Status s = CheckNewJob(parent, ""); !s.ok()) return s;
    for (size_t i = 0; i < children.size(); ++i) {
      const std::string what = "child " + std::to_string(i) + ": ";
      if (!children[i].request_id.empty()) return Status::InvalidArgument(what + "request_id must be empty");
      if (!children[i].tenant.empty() && children[i].tenant != parent.tenant) {
        return Status::InvalidArgument(what + "tenant differs from the parent's");
      }
      if (Status s = CheckNewJob(children[i], what); !s.ok()) return s;
    }
    std::lock_guard lock(mu_);
    // Everything below is one transaction: a failure at any insert rolls back the parent
    // and every child inserted before it (Txn's destructor).
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    if (!parent.request_id.empty()) {
      bool found = false;
      Status s = SelectOne(kSelectByRequest, {parent.tenant, parent.request_id}, out, &found);
      if (!s.ok()) return s;
      if (found) {
        if (created != nullptr) *created = false;
        return txn.Commit();
      }
    }
    // Each point is looked up in the cache on its own: only the points that changed run.
    std::vector<CacheSource> sources(children.size());
    int64_t queued = 0;
    for (size_t i = 0; i < children.size(); ++i) {
      if (parent.use_cache) {
        if (Status s = FindCacheSource(parent.tenant, children[i].result_hash, &sources[i]); !s.ok()) return s;
      }
      if (!sources[i].found) ++queued;
    }
    if (queued > 0) {
      if (Status s = CheckQueuedQuota(parent.tenant, parent.max_queued_jobs, queued); !s.ok()) return s;
    }
    std::string parent_id;
    if (Status s = Insert(parent, now_us, "", -1, static_cast<int>(children.size()), &parent_id); !s.ok()) {
      return s;
    }
    for (size_t i = 0; i < children.size(); ++i) {
      NewJob child = children[i];
      child.tenant = parent.tenant;
      std::string child_id;
      if (Status s = Insert(child, now_us, parent_id, static_cast<int>(i), 0, &child_id); !s.ok()) return s;
      if (sources[i].found) {
        if (Status s = MarkCached(child_id, sources[i], now_us); !s.ok()) return s;
      }
    }
    bool found = false;
    if (Status s = SelectOne(kSelectById, {parent_id}, out, &found); !s.ok()) return s;
    if (!found) return Status::Internal("inserted job " + parent_id + " not found");
    if (Status s = txn.Commit(); !s.ok()) return s;
    if (created != nullptr) *created = true;
    return Status::Ok();
  }

  Status GetByRequestId(const std::string& tenant, const std::string& request_id, JobRecord* out,
                        bool* found) override {
    *found = false;
    if (request_id.empty()) return Status::InvalidArgument("request_id is required");
    std::lock_guard lock(mu_);
    return SelectOne(kSelectByRequest, {tenant, request_id}, out, found);
  }

  Status ListChildren(const std::string& parent_id, std::vector<JobRecord>* out) override {
    out->clear();
    if (parent_id.empty()) return Status::InvalidArgument("parent id is required");
    std::lock_guard lock(mu_);
    if (Status s = Prepare(kSelectChildren); !s.ok()) return s;
    Stmt st(Cached(kSelectChildren));
    st.Bind(1, parent_id);
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) ReadRecord(st.get(), &out->emplace_back());
    if (rc != SQLITE_DONE) return Err(rc, "list children");
    return Status::Ok();
  }

  Status CountOpenChildren(const std::string& parent_id, int64_t* open) override {
    if (parent_id.empty()) return Status::InvalidArgument("parent id is required");
    std::lock_guard lock(mu_);
    if (Status s = Prepare(kCountOpenChildren); !s.ok()) return s;
    Stmt st(Cached(kCountOpenChildren));
    st.Bind(1, parent_id);
    if (const int rc = st.Step(); rc != SQLITE_ROW) return Err(rc, "count open children");
    *open = sqlite3_column_int64(st.get(), 0);
    return Status::Ok();
  }

  Status FinishParent(const std::string& id, JobState state, int error_code, const std::string& message,
                      const std::string& result_file, int64_t now_us, bool* finished) override {
    if (!IsTerminal(state)) return Status::InvalidArgument("a parent finishes in a terminal state");
    *finished = false;
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    int changes = 0;
    Status s = Exec(kFinishParent,
                    {Arg(id), Arg(int64_t{static_cast<int>(state)}), Arg(int64_t{error_code}), Arg(message),
                     Arg(result_file), Arg(now_us)},
                    &changes);
    if (!s.ok()) return s;
    if (s = txn.Commit(); !s.ok()) return s;
    *finished = changes > 0;
    return Status::Ok();
  }

  Status ListFinishableParents(std::vector<std::string>* ids) override {
    ids->clear();
    std::lock_guard lock(mu_);
    if (Status s = Prepare(kSelectFinishableParents); !s.ok()) return s;
    Stmt st(Cached(kSelectFinishableParents));
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) ids->push_back(ColumnText(st.get(), 0));
    if (rc != SQLITE_DONE) return Err(rc, "list finishable parents");
    return Status::Ok();
  }

  Status Get(const std::string& tenant, const std::string& id, JobRecord* out) override {
    std::lock_guard lock(mu_);
    bool found = false;
    Status s = SelectOne(kSelectByTenantId, {id, tenant}, out, &found);
    if (!s.ok()) return s;
    return found ? Status::Ok() : NotFound(id);
  }

  Status GetById(const std::string& id, JobRecord* out) override {
    std::lock_guard lock(mu_);
    bool found = false;
    Status s = SelectOne(kSelectById, {id}, out, &found);
    if (!s.ok()) return s;
    return found ? Status::Ok() : NotFound(id);
  }

  Status List(const ListFilter& filter, ListPage* out) override {
    if (filter.tenant.empty()) return Status::InvalidArgument("tenant is required");
    if (filter.page_size < 0 || filter.page_size > kMaxPageSize) {
      return Status::InvalidArgument("page_size must be in 0..1000 (0 = default 50), got " +
                                     std::to_string(filter.page_size));
    }
    if (filter.after_seq < 0) return Status::InvalidArgument("invalid page token");
    const int page_size = filter.page_size == 0 ? kDefaultPageSize : filter.page_size;

    std::lock_guard lock(mu_);
    if (Status s = Prepare(kSelectPage); !s.ok()) return s;
    Stmt st(Cached(kSelectPage));
    st.Bind(1, filter.tenant);
    st.Bind(2, filter.after_seq);
    if (filter.state.has_value()) {
      st.Bind(3, static_cast<int>(*filter.state));
    } else {
      st.BindNull(3);
    }
    st.Bind(4, filter.kind);
    // One extra row tells whether another page exists without a COUNT query.
    st.Bind(5, page_size + 1);
    st.Bind(6, filter.parent_id);

    out->jobs.clear();
    out->next_after_seq = 0;
    bool more = false;
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) {
      if (static_cast<int>(out->jobs.size()) == page_size) {
        more = true;
        break;
      }
      ReadRecord(st.get(), &out->jobs.emplace_back());
    }
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Err(rc, "list jobs");
    if (more) out->next_after_seq = out->jobs.back().seq;
    return Status::Ok();
  }

  Status RequestCancel(const std::string& tenant, const std::string& id, int64_t now_us,
                       JobRecord* out) override {
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    bool found = false;
    Status s = SelectOne(kSelectByTenantId, {id, tenant}, out, &found);
    if (!s.ok()) return s;
    if (!found) return NotFound(id);
    if (out->child_count > 0 && !IsTerminal(out->state)) {
      // A parent: its children follow the single-job rules, the parent itself only records
      // the request (it ends in FinishParent once the running children have stopped).
      int changes = 0;
      for (const char* sql : {kCancelQueuedChildren, kCancelRunningChildren, kCancelParent}) {
        if (s = Exec(sql, {Arg(id), Arg(now_us)}, &changes); !s.ok()) return s;
      }
      if (s = SelectOne(kSelectById, {id}, out, &found); !s.ok()) return s;
      return txn.Commit();
    }
    const char* sql = nullptr;
    if (out->state == JobState::kQueued) sql = kCancelQueued;
    if (out->state == JobState::kRunning) sql = kCancelRunning;
    if (sql != nullptr) {
      int changes = 0;
      if (s = Exec(sql, {Arg(id), Arg(now_us)}, &changes); !s.ok()) return s;
      if (s = SelectOne(kSelectById, {id}, out, &found); !s.ok()) return s;
    }
    return txn.Commit();
  }

  Status Retry(const std::string& tenant, const std::string& id, int64_t now_us, JobRecord* out) override {
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    bool found = false;
    if (Status s = SelectOne(kSelectByTenantId, {id, tenant}, out, &found); !s.ok()) return s;
    if (!found) return NotFound(id);
    if (out->state != JobState::kFailed && out->state != JobState::kDeadLetter) {
      return Status::FailedPrecondition(std::string("job ") + id + " is " + JobStateName(out->state) +
                                        "; only FAILED and DEAD_LETTER jobs can be retried");
    }
    int changes = 0;
    if (out->child_count > 0) {
      // A sweep: its failed points run again; the parent is live again (and finishable at
      // once when no point failed, e.g. its table could not be written).
      if (Status s = Exec(kRequeueChildren, {Arg(id), Arg(now_us)}, &changes); !s.ok()) return s;
      if (Status s = Exec(kReopenParent, {Arg(id), Arg(now_us)}, &changes); !s.ok()) return s;
    } else {
      if (!out->parent_id.empty()) {
        JobRecord parent;
        if (Status s = SelectOne(kSelectById, {out->parent_id}, &parent, &found); !s.ok()) return s;
        if (found && IsTerminal(parent.state)) {
          if (parent.state == JobState::kCancelled || parent.cancel_requested) {
            return Status::FailedPrecondition("job " + id + " is a point of sweep " + parent.id +
                                              ", which was cancelled; retry the sweep's points only while it is not");
          }
          if (Status s = Exec(kReopenParent, {Arg(parent.id), Arg(now_us)}, &changes); !s.ok()) return s;
        }
      }
      if (Status s = Exec(kRequeue, {Arg(id), Arg(now_us)}, &changes); !s.ok()) return s;
    }
    if (Status s = SelectOne(kSelectById, {id}, out, &found); !s.ok()) return s;
    return txn.Commit();
  }

  Status LeaseNext(const std::string& worker_id, int64_t lease_duration_us, int64_t now_us,
                   std::optional<JobRecord>* out, const LeaseLimits& limits) override {
    if (worker_id.empty()) return Status::InvalidArgument("worker_id is required");
    if (lease_duration_us <= 0) return Status::InvalidArgument("lease duration must be > 0");
    out->reset();
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;

    // Tenants at their running limit are skipped, so their queued jobs wait (counted in this
    // transaction: two workers leasing at once cannot both take the last slot).
    std::vector<std::string> blocked;
    if (!limits.max_running_per_tenant.empty()) {
      if (Status s = Prepare(kCountRunningByTenant); !s.ok()) return s;
      Stmt st(Cached(kCountRunningByTenant));
      int rc;
      while ((rc = st.Step()) == SQLITE_ROW) {
        const std::string tenant = ColumnText(st.get(), 0);
        const auto it = limits.max_running_per_tenant.find(tenant);
        if (it != limits.max_running_per_tenant.end() && it->second > 0 &&
            sqlite3_column_int64(st.get(), 1) >= it->second) {
          blocked.push_back(tenant);
        }
      }
      if (rc != SQLITE_DONE) return Err(rc, "count running jobs");
    }

    std::string id, parent_id;
    {
      if (Status s = Prepare(kNextQueued); !s.ok()) return s;
      Stmt st(Cached(kNextQueued));
      st.Bind(1, now_us);
      st.Bind(2, JsonStringArray(blocked));
      const int rc = st.Step();
      if (rc == SQLITE_DONE) return txn.Commit();
      if (rc != SQLITE_ROW) return Err(rc, "select next queued job");
      id = ColumnText(st.get(), 0);
      parent_id = ColumnText(st.get(), 1);
    }
    std::string token;
    if (Status s = RandomHex(16, &token); !s.ok()) return s;
    int changes = 0;
    Status s = Exec(kLease,
                    {Arg(id), Arg(worker_id), Arg(token), Arg(now_us + lease_duration_us),
                     Arg(now_us), Arg(int64_t{kStagePreparing})},
                    &changes);
    if (!s.ok()) return s;
    if (!parent_id.empty()) {
      if (s = Exec(kStartParent, {Arg(parent_id), Arg(now_us)}, &changes); !s.ok()) return s;
    }
    JobRecord rec;
    bool found = false;
    if (s = SelectOne(kSelectById, {id}, &rec, &found); !s.ok()) return s;
    if (s = txn.Commit(); !s.ok()) return s;
    *out = std::move(rec);
    return Status::Ok();
  }

  Status Heartbeat(const std::string& id, const std::string& lease_token, int stage,
                   const JobProgress& progress, int64_t lease_duration_us, int64_t now_us,
                   bool* cancel_requested) override {
    // NaN would be stored as NULL and trip the NOT NULL constraint with an opaque message.
    if (!std::isfinite(progress.fraction)) {
      return Status::InvalidArgument("progress fraction must be finite");
    }
    if (lease_duration_us <= 0) return Status::InvalidArgument("lease duration must be > 0");
    // A parent holds no lease and its token is empty: an empty token must never match.
    if (lease_token.empty()) return Status::FailedPrecondition("lease on job " + id + " is not held (no token)");
    const double eta = std::isfinite(progress.eta_seconds) ? progress.eta_seconds : -1.0;
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    if (Status s = Prepare(kHeartbeat); !s.ok()) return s;
    bool requested = false;
    {
      Stmt st(Cached(kHeartbeat));
      st.Bind(1, id);
      st.Bind(2, lease_token);
      st.Bind(3, stage);
      st.Bind(4, progress.fraction);
      st.Bind(5, progress.detail);
      st.Bind(6, eta);
      st.Bind(7, progress.step_index);
      st.Bind(8, progress.step_count);
      st.Bind(9, now_us + lease_duration_us);
      st.Bind(10, now_us);
      int rc = st.Step();
      if (rc == SQLITE_DONE) return LeaseLost(id);
      if (rc != SQLITE_ROW) return Err(rc, "heartbeat");
      requested = sqlite3_column_int(st.get(), 0) != 0;
      // RETURNING rows must be stepped to completion before the update is final.
      while ((rc = st.Step()) == SQLITE_ROW) {
      }
      if (rc != SQLITE_DONE) return Err(rc, "heartbeat");
    }
    if (Status s = txn.Commit(); !s.ok()) return s;
    if (cancel_requested != nullptr) *cancel_requested = requested;
    return Status::Ok();
  }

  Status Complete(const std::string& id, const std::string& lease_token,
                  const std::string& result_file, int64_t now_us) override {
    return FencedUpdate(kComplete, id, lease_token, {Arg(id), Arg(lease_token), Arg(result_file), Arg(now_us)});
  }

  Status Fail(const std::string& id, const std::string& lease_token, int error_code,
              const std::string& message, int64_t now_us) override {
    return FencedUpdate(
        kFail, id, lease_token,
        {Arg(id), Arg(lease_token), Arg(int64_t{error_code}), Arg(message), Arg(now_us)});
  }

  Status FailTransient(const std::string& id, const std::string& lease_token, int error_code,
                       const std::string& message, const RetryPolicy& policy, int64_t now_us,
                       JobState* state) override {
    if (lease_token.empty()) return Status::FailedPrecondition("lease on job " + id + " is not held (no token)");
    if (policy.max_failed_run_attempts < 1) return Status::InvalidArgument("max_failed_run_attempts must be >= 1");
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    int failed_before = 0;
    bool stop_requested = false;
    {
      if (Status s = Prepare(kSelectLeaseHolder); !s.ok()) return s;
      Stmt st(Cached(kSelectLeaseHolder));
      st.Bind(1, id);
      st.Bind(2, lease_token);
      const int rc = st.Step();
      if (rc == SQLITE_DONE) return LeaseLost(id);
      if (rc != SQLITE_ROW) return Err(rc, "select lease holder");
      failed_before = sqlite3_column_int(st.get(), 0);
      stop_requested = sqlite3_column_int(st.get(), 1) != 0;
    }
    int changes = 0;
    JobState to;
    const int n = failed_before + 1;
    if (stop_requested) {
      // Someone wants it stopped: running it again would defy them.
      to = JobState::kFailed;
      if (Status s = Exec(kFail, {Arg(id), Arg(lease_token), Arg(int64_t{error_code}), Arg(message), Arg(now_us)},
                          &changes);
          !s.ok()) {
        return s;
      }
    } else if (n >= policy.max_failed_run_attempts) {
      to = JobState::kDeadLetter;
      const std::string why = "the run failed " + std::to_string(n) +
                              " times with a transient error (max_failed_run_attempts = " +
                              std::to_string(policy.max_failed_run_attempts) + "); last error: " + message;
      if (Status s = Exec(kFailToDeadLetter, {Arg(id), Arg(int64_t{n}), Arg(int64_t{error_code}), Arg(why), Arg(now_us)},
                          &changes);
          !s.ok()) {
        return s;
      }
    } else {
      to = JobState::kQueued;
      if (Status s = Exec(kFailToQueued,
                          {Arg(id), Arg(int64_t{n}), Arg(int64_t{error_code}), Arg(message),
                           Arg(now_us + RetryBackoffMicros(policy, n)), Arg(now_us)},
                          &changes);
          !s.ok()) {
        return s;
      }
    }
    if (Status s = txn.Commit(); !s.ok()) return s;
    if (state != nullptr) *state = to;
    return Status::Ok();
  }

  Status AcknowledgeCancel(const std::string& id, const std::string& lease_token,
                           int64_t now_us) override {
    return FencedUpdate(kAckCancel, id, lease_token, {Arg(id), Arg(lease_token), Arg(now_us)});
  }

  Status CountByState(std::map<JobState, int64_t>* out) override {
    out->clear();
    std::lock_guard lock(mu_);
    if (Status s = Prepare(kCountByState); !s.ok()) return s;
    Stmt st(Cached(kCountByState));
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) {
      (*out)[static_cast<JobState>(sqlite3_column_int(st.get(), 0))] = sqlite3_column_int64(st.get(), 1);
    }
    return rc == SQLITE_DONE ? Status::Ok() : Err(rc, "count jobs by state");
  }

  Status ReclaimExpiredLeases(const RetryPolicy& policy, int64_t now_us, std::vector<JobTransition>* out) override {
    struct Expired {
      std::string id;
      int lost_before;
      bool cancel_requested;
      StopReason stop_reason;
      std::string last_error;
      std::string kind;
      std::string parent_id;
      int64_t start_time_us;
    };
    if (out != nullptr) out->clear();
    if (policy.max_lost_worker_attempts < 1) return Status::InvalidArgument("max_lost_worker_attempts must be >= 1");
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    std::vector<Expired> expired;
    {
      if (Status s = Prepare(kSelectExpired); !s.ok()) return s;
      Stmt st(Cached(kSelectExpired));
      st.Bind(1, now_us);
      int rc;
      while ((rc = st.Step()) == SQLITE_ROW) {
        sqlite3_stmt* r = st.get();
        expired.push_back({ColumnText(r, 0), sqlite3_column_int(r, 1), sqlite3_column_int(r, 2) != 0,
                           static_cast<StopReason>(sqlite3_column_int(r, 3)), ColumnText(r, 4), ColumnText(r, 5),
                           ColumnText(r, 6), sqlite3_column_int64(r, 7)});
      }
      if (rc != SQLITE_DONE) return Err(rc, "select expired leases");
    }
    std::vector<JobTransition> transitions;
    for (const Expired& e : expired) {
      int changes = 0;
      Status s;
      JobTransition& t = transitions.emplace_back();
      t.id = e.id;
      t.kind = e.kind;
      t.parent_id = e.parent_id;
      t.start_time_us = e.start_time_us;
      const int n = e.lost_before + 1;
      if (e.cancel_requested) {
        // Asked to stop and gone: the stop is done. A wall-time stop ends FAILED.
        t.state = e.stop_reason == StopReason::kWallTime ? JobState::kFailed : JobState::kCancelled;
        t.end_time_us = now_us;
        s = Exec(kExpireToCancelled, {Arg(e.id), Arg(now_us)}, &changes);
      } else if (n >= policy.max_lost_worker_attempts) {
        t.state = JobState::kDeadLetter;
        t.end_time_us = now_us;
        std::string why = "the worker was lost " + std::to_string(n) +
                          " times (its lease expired; max_lost_worker_attempts = " +
                          std::to_string(policy.max_lost_worker_attempts) + ")";
        if (!e.last_error.empty()) why += "; last error: " + e.last_error;
        s = Exec(kExpireToDeadLetter, {Arg(e.id), Arg(now_us), Arg(int64_t{n}), Arg(int64_t{kLostCode}), Arg(why)},
                 &changes);
      } else {
        t.state = JobState::kQueued;
        t.not_before_us = now_us + RetryBackoffMicros(policy, n);
        s = Exec(kExpireToQueued, {Arg(e.id), Arg(now_us), Arg(int64_t{n}), Arg(t.not_before_us)}, &changes);
      }
      if (!s.ok()) return s;
    }
    if (Status s = txn.Commit(); !s.ok()) return s;
    if (out != nullptr) *out = std::move(transitions);
    return Status::Ok();
  }

  Status StopOverdue(int64_t default_max_wall_us, int64_t now_us, std::vector<std::string>* ids) override {
    if (ids != nullptr) ids->clear();
    if (default_max_wall_us < 0) return Status::InvalidArgument("the default wall-time limit must be >= 0");
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    std::vector<std::pair<std::string, int64_t>> overdue;  // id, its own limit (0 = default)
    {
      if (Status s = Prepare(kSelectOverdue); !s.ok()) return s;
      Stmt st(Cached(kSelectOverdue));
      st.Bind(1, now_us);
      st.Bind(2, default_max_wall_us);
      int rc;
      while ((rc = st.Step()) == SQLITE_ROW) {
        overdue.emplace_back(ColumnText(st.get(), 0), sqlite3_column_int64(st.get(), 1));
      }
      if (rc != SQLITE_DONE) return Err(rc, "select overdue jobs");
    }
    std::vector<std::string> stopped;
    for (const auto& [id, own] : overdue) {
      const int64_t limit = own > 0 ? own : default_max_wall_us;
      const std::string why = "the run exceeded its wall-time limit of " + SecondsText(limit) + " s (" +
                              (own > 0 ? "spec.max_wall_seconds" : "sorterd --max-job-wall-seconds") +
                              "); it was stopped and is not retried";
      int changes = 0;
      if (Status s = Exec(kStopOverdue, {Arg(id), Arg(int64_t{kLostCode}), Arg(why), Arg(now_us)}, &changes); !s.ok()) {
        return s;
      }
      if (changes > 0) stopped.push_back(id);
    }
    if (Status s = txn.Commit(); !s.ok()) return s;
    if (ids != nullptr) *ids = std::move(stopped);
    return Status::Ok();
  }

 private:
  // A bound value for Exec(): text or integer.
  struct Arg {
    Arg(std::string v) : text(std::move(v)), is_text(true) {}
    Arg(const char* v) : text(v), is_text(true) {}
    Arg(int64_t v) : integer(v) {}
    std::string text;
    int64_t integer = 0;
    bool is_text = false;
  };

  // One CreateJob waiting for its group commit (Create above).
  struct PendingCreate {
    const NewJob* job;
    int64_t now_us;
    JobRecord* out;
    bool created = false;
    Status status = Status::Ok();
    bool done = false;
  };

  void RunCreateBatch(const std::vector<PendingCreate*>& batch) {
    auto fail_all = [&](const Status& s) {
      for (PendingCreate* p : batch) p->status = s;
    };
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return fail_all(s);
    int changes = 0;
    for (PendingCreate* p : batch) {
      if (Status s = Exec("SAVEPOINT create_job", {}, &changes); !s.ok()) return fail_all(s);
      p->status = CreateInTransaction(*p->job, p->now_us, p->out, &p->created);
      if (!p->status.ok()) {
        if (Status s = Exec("ROLLBACK TO create_job", {}, &changes); !s.ok()) return fail_all(s);
      }
      if (Status s = Exec("RELEASE create_job", {}, &changes); !s.ok()) return fail_all(s);
    }
    if (Status s = txn.Commit(); !s.ok()) return fail_all(s);
  }

  // The body of one create, inside an open transaction.
  Status CreateInTransaction(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) {
    *created = false;
    // 1. Idempotency first: a repeated request is answered even when the tenant is now at
    // its quota.
    if (!job.request_id.empty()) {
      bool found = false;
      Status s = SelectOne(kSelectByRequest, {job.tenant, job.request_id}, out, &found);
      if (!s.ok() || found) return s;
    }
    // 2. The result cache: a hit queues nothing, so no quota can refuse it.
    CacheSource source;
    if (job.use_cache) {
      if (Status s = FindCacheSource(job.tenant, job.result_hash, &source); !s.ok()) return s;
    }
    // 3. The queued-jobs quota, counted in this transaction: no concurrent create can slip
    // in between the count and the insert.
    if (!source.found) {
      if (Status s = CheckQueuedQuota(job.tenant, job.max_queued_jobs, 1); !s.ok()) return s;
    }
    std::string id;
    if (Status s = Insert(job, now_us, /*parent_id=*/"", /*point_index=*/-1, /*child_count=*/0, &id); !s.ok()) {
      return s;
    }
    if (source.found) {
      if (Status s = MarkCached(id, source, now_us); !s.ok()) return s;
    }
    bool found = false;
    if (Status s = SelectOne(kSelectById, {id}, out, &found); !s.ok()) return s;
    if (!found) return Status::Internal("inserted job " + id + " not found");
    *created = true;
    return Status::Ok();
  }

  // BEGIN IMMEDIATE takes the write lock up front: a deferred transaction that reads and
  // then writes can fail with SQLITE_BUSY at the write, past the busy handler's help.
  class Txn {
   public:
    explicit Txn(SqliteJobStore* store) : store_(store) {}
    ~Txn() {
      if (open_ && !sqlite3_get_autocommit(store_->db_)) {
        int changes = 0;
        (void)store_->Exec("ROLLBACK", {}, &changes);
      }
    }
    Txn(const Txn&) = delete;
    Txn& operator=(const Txn&) = delete;
    Status Begin() {
      int changes = 0;
      Status s = store_->Exec("BEGIN IMMEDIATE", {}, &changes);
      open_ = s.ok();
      return s;
    }
    Status Commit() {
      int changes = 0;
      Status s = store_->Exec("COMMIT", {}, &changes);
      if (s.ok()) open_ = false;
      return s;
    }

   private:
    SqliteJobStore* store_;
    bool open_ = false;
  };

  // What the store itself requires of a new row (the server validates the API fields).
  static Status CheckNewJob(const NewJob& job, const std::string& what) {
    if (job.max_wall_us < 0) {
      return Status::InvalidArgument(what + "max_wall_us must be >= 0, got " + std::to_string(job.max_wall_us));
    }
    if (job.max_queued_jobs < 0) return Status::InvalidArgument(what + "max_queued_jobs must be >= 0");
    return Status::Ok();
  }

  struct CacheSource {
    bool found = false;
    std::string origin;       // the job that ran (a hit on a hit points at the first)
    std::string result_file;
  };

  // The tenant's newest SUCCEEDED job with `hash`; runs inside the caller's transaction.
  Status FindCacheSource(const std::string& tenant, const std::string& hash, CacheSource* out) {
    *out = CacheSource{};
    if (hash.empty()) return Status::Ok();
    if (Status s = Prepare(kSelectCacheSource); !s.ok()) return s;
    Stmt st(Cached(kSelectCacheSource));
    st.Bind(1, tenant);
    st.Bind(2, hash);
    const int rc = st.Step();
    if (rc == SQLITE_DONE) return Status::Ok();
    if (rc != SQLITE_ROW) return Err(rc, "look up the result cache");
    out->found = true;
    const std::string id = ColumnText(st.get(), 0);
    out->result_file = ColumnText(st.get(), 1);
    const std::string from = ColumnText(st.get(), 2);
    out->origin = from.empty() ? id : from;
    return Status::Ok();
  }

  Status MarkCached(const std::string& id, const CacheSource& source, int64_t now_us) {
    int changes = 0;
    if (Status s = Exec(kMarkCached, {Arg(id), Arg(source.result_file), Arg(source.origin), Arg(now_us)}, &changes);
        !s.ok()) {
      return s;
    }
    return changes == 1 ? Status::Ok() : Status::Internal("job " + id + " could not be marked as a cache hit");
  }

  // ResourceExhausted when `adding` more queued jobs would take the tenant past `limit`
  // (0 = none); runs inside the caller's transaction. The message is the one
  // server/job_quotas.h gives for the other quotas.
  Status CheckQueuedQuota(const std::string& tenant, int64_t limit, int64_t adding) {
    if (limit <= 0) return Status::Ok();
    if (Status s = Prepare(kCountQueued); !s.ok()) return s;
    Stmt st(Cached(kCountQueued));
    st.Bind(1, tenant);
    const int rc = st.Step();
    if (rc != SQLITE_ROW) return Err(rc, "count queued jobs");
    const int64_t queued = sqlite3_column_int64(st.get(), 0);
    if (queued + adding <= limit) return Status::Ok();
    return Status::ResourceExhausted("quota max_queued_jobs of tenant " + tenant + ": limit " + std::to_string(limit) +
                                     ", in use " + std::to_string(queued) + ", this job needs " +
                                     std::to_string(adding) + " more");
  }

  // Inserts one QUEUED row under a fresh id; runs inside the caller's transaction.
  Status Insert(const NewJob& job, int64_t now_us, const std::string& parent_id, int point_index, int child_count,
                std::string* id_out) {
    if (Status s = Prepare(kInsert); !s.ok()) return s;
    // A 64-bit id collision is astronomically unlikely but cheap to survive.
    for (int attempt = 0;; ++attempt) {
      std::string hex;
      if (Status s = RandomHex(8, &hex); !s.ok()) return s;
      const std::string id = "j" + hex;
      Stmt st(Cached(kInsert));
      st.Bind(1, id);
      st.Bind(2, job.tenant);
      st.Bind(3, job.request_id);
      st.Bind(4, job.kind);
      st.Bind(5, job.label);
      st.Bind(6, job.priority);
      st.BindBlob(7, job.spec);
      st.Bind(8, now_us);
      st.Bind(9, parent_id);
      st.Bind(10, point_index);
      st.Bind(11, child_count);
      st.Bind(12, job.max_wall_us);
      st.Bind(13, job.result_hash);
      const int rc = st.Step();
      if (rc == SQLITE_CONSTRAINT_UNIQUE && attempt < 3) continue;
      if (rc != SQLITE_DONE) return Err(rc, "insert job");
      *id_out = id;
      return Status::Ok();
    }
  }

  Status Err(int rc, std::string_view what) const {
    return SqliteError(db_, rc, path_ + ": " + std::string(what));
  }

  static Status NotFound(const std::string& id) {
    return Status::NotFound("job " + id + " not found");
  }

  Status Prepare(const char* sql) {
    auto it = cache_.find(sql);
    if (it != cache_.end()) return Status::Ok();
    sqlite3_stmt* st = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &st, nullptr);
    if (rc != SQLITE_OK) return Err(rc, std::string("prepare ") + sql);
    cache_.emplace(sql, st);
    return Status::Ok();
  }
  sqlite3_stmt* Cached(const char* sql) { return cache_.at(sql); }

  // Runs a statement that returns no rows we care about.
  Status Exec(const char* sql, std::initializer_list<Arg> args, int* changes) {
    if (Status s = Prepare(sql); !s.ok()) return s;
    Stmt st(Cached(sql));
    int i = 1;
    for (const Arg& a : args) {
      if (a.is_text) {
        st.Bind(i++, a.text);
      } else {
        st.Bind(i++, a.integer);
      }
    }
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) {
    }
    if (rc != SQLITE_DONE) return Err(rc, sql);
    *changes = sqlite3_changes(db_);
    return Status::Ok();
  }

  Status SelectOne(const char* sql, std::initializer_list<std::string_view> args, JobRecord* out,
                   bool* found) {
    if (Status s = Prepare(sql); !s.ok()) return s;
    Stmt st(Cached(sql));
    int i = 1;
    for (std::string_view a : args) st.Bind(i++, a);
    const int rc = st.Step();
    *found = rc == SQLITE_ROW;
    if (rc == SQLITE_ROW) {
      ReadRecord(st.get(), out);
      return Status::Ok();
    }
    if (rc == SQLITE_DONE) return Status::Ok();
    return Err(rc, "select job");
  }

  // Complete/Fail/AcknowledgeCancel: the update only matches while the caller's token is
  // the current one, so a worker whose lease lapsed cannot touch a re-leased job.
  Status FencedUpdate(const char* sql, const std::string& id, const std::string& lease_token,
                      std::initializer_list<Arg> args) {
    // A parent holds no lease and its token is empty: an empty token must never match.
    if (lease_token.empty()) return Status::FailedPrecondition("lease on job " + id + " is not held (no token)");
    std::lock_guard lock(mu_);
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    int changes = 0;
    if (Status s = Exec(sql, args, &changes); !s.ok()) return s;
    if (changes == 0) return LeaseLost(id);
    return txn.Commit();
  }

  // Explains why a fenced update matched nothing. Runs inside the caller's transaction.
  Status LeaseLost(const std::string& id) {
    if (Status s = Prepare(kSelectState); !s.ok()) return s;
    Stmt st(Cached(kSelectState));
    st.Bind(1, id);
    const int rc = st.Step();
    if (rc == SQLITE_DONE) return NotFound(id);
    if (rc != SQLITE_ROW) return Err(rc, "select job state");
    const auto state = static_cast<JobState>(sqlite3_column_int(st.get(), 0));
    std::string why = state == JobState::kRunning
                          ? "the token does not match the current lease"
                          : std::string("the job is ") + JobStateName(state);
    return Status::FailedPrecondition("lease on job " + id + " is no longer held (" + why + ")");
  }

  // For constant SQL only (pragmas, migrations); may hold several statements.
  Status ExecScript(std::string_view script) {
    const char* p = script.data();
    const char* end = script.data() + script.size();
    while (p < end) {
      sqlite3_stmt* st = nullptr;
      const char* tail = nullptr;
      int rc = sqlite3_prepare_v2(db_, p, static_cast<int>(end - p), &st, &tail);
      if (rc != SQLITE_OK) return Err(rc, "prepare script");
      p = tail;
      if (st == nullptr) continue;  // whitespace or a comment
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      }
      Status s = rc == SQLITE_DONE ? Status::Ok() : Err(rc, "run script");
      sqlite3_finalize(st);
      if (!s.ok()) return s;
    }
    return Status::Ok();
  }

  Status QueryText(const char* sql, std::string* out) {
    sqlite3_stmt* st = nullptr;
    int rc = sqlite3_prepare_v2(db_, sql, -1, &st, nullptr);
    if (rc != SQLITE_OK) return Err(rc, sql);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) *out = ColumnText(st, 0);
    Status s = (rc == SQLITE_ROW || rc == SQLITE_DONE) ? Status::Ok() : Err(rc, sql);
    sqlite3_finalize(st);
    return s;
  }

  Status Migrate() {
    Txn txn(this);
    if (Status s = txn.Begin(); !s.ok()) return s;
    Status s = ExecScript(
        "CREATE TABLE IF NOT EXISTS schema_migrations ("
        "version INTEGER PRIMARY KEY, applied_at INTEGER NOT NULL)");
    if (!s.ok()) return s;
    std::string current_text;
    if (s = QueryText("SELECT COALESCE(MAX(version), 0) FROM schema_migrations", &current_text);
        !s.ok()) {
      return s;
    }
    const long long current = std::stoll(current_text);
    if (current > static_cast<long long>(kMigrations.size())) {
      return Status::FailedPrecondition("job store schema version " + current_text +
                                        " is newer than this binary supports (" +
                                        std::to_string(kMigrations.size()) + ")");
    }
    for (size_t v = static_cast<size_t>(current) + 1; v <= kMigrations.size(); ++v) {
      if (s = ExecScript(kMigrations[v - 1]); !s.ok()) return s;
      int changes = 0;
      s = Exec("INSERT INTO schema_migrations (version, applied_at) VALUES (?1, ?2)",
               {Arg(static_cast<int64_t>(v)), Arg(WallClockMicros())}, &changes);
      if (!s.ok()) return s;
    }
    return txn.Commit();
  }

  std::mutex mu_;
  // Group commit of creates (Create): guards the waiting list; never held with mu_ waited on.
  std::mutex batch_mu_;
  std::condition_variable batch_cv_;
  std::vector<PendingCreate*> pending_creates_;
  bool batch_running_ = false;
  std::string path_;
  sqlite3* db_ = nullptr;
  // Keyed by the address of the SQL constant; every SQL string used is a literal.
  std::unordered_map<const char*, sqlite3_stmt*> cache_;
};

}  // namespace

Status OpenSqliteJobStore(const std::string& path, std::unique_ptr<JobStore>* out) {
  return OpenSqliteJobStore(path, SqliteStoreOptions{}, out);
}

Status OpenSqliteJobStore(const std::string& path, const SqliteStoreOptions& options,
                          std::unique_ptr<JobStore>* out) {
  auto store = std::make_unique<SqliteJobStore>();
  if (Status s = store->Open(path, options); !s.ok()) return s;
  *out = std::move(store);
  return Status::Ok();
}

}  // namespace sorter::storage
