#include "storage/sqlite_job_schema.h"

#include <array>
#include <chrono>
#include <string_view>

#include "storage/sqlite_statement.h"

namespace sorter::storage {
namespace {

// Append only. An applied migration is never edited: databases in the field already ran
// it, and the version number is all that records what they ran.
constexpr std::array<std::string_view, 4> kMigrations = {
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
    // 4: retention. When a job's result file was removed (0: stored); the files' rows by
    // name, for marking a removal and for the start-up check of unreferenced files.
    R"sql(
ALTER TABLE jobs ADD COLUMN results_removed_us INTEGER NOT NULL DEFAULT 0 CHECK (results_removed_us >= 0);
CREATE INDEX jobs_result_file ON jobs (result_file) WHERE result_file <> '';
)sql",
};

int64_t WallClockMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Status ApplyMigrations(sqlite3* db, const std::string& path) {
  Status s = ExecSqliteScript(db,
                              "CREATE TABLE IF NOT EXISTS schema_migrations ("
                              "version INTEGER PRIMARY KEY, applied_at INTEGER NOT NULL)",
                              path);
  if (!s.ok()) return s;
  std::string current_text;
  if (s = QuerySqliteText(db, "SELECT COALESCE(MAX(version), 0) FROM schema_migrations", path, &current_text);
      !s.ok()) {
    return s;
  }
  const long long current = std::stoll(current_text);
  if (current > static_cast<long long>(kMigrations.size())) {
    return Status::FailedPrecondition("job store schema version " + current_text +
                                      " is newer than this binary supports (" + std::to_string(kMigrations.size()) +
                                      ")");
  }
  for (size_t v = static_cast<size_t>(current) + 1; v <= kMigrations.size(); ++v) {
    if (s = ExecSqliteScript(db, kMigrations[v - 1], path); !s.ok()) return s;
    sqlite3_stmt* raw = nullptr;
    const int rc =
        sqlite3_prepare_v2(db, "INSERT INTO schema_migrations (version, applied_at) VALUES (?1, ?2)", -1, &raw, nullptr);
    if (rc != SQLITE_OK) return SqliteError(db, rc, path + ": record migration");
    {
      SqliteStatement st(raw);
      st.Bind(1, static_cast<int64_t>(v));
      st.Bind(2, WallClockMicros());
      const int step = st.Step();
      if (step != SQLITE_DONE) s = SqliteError(db, step, path + ": record migration");
    }
    sqlite3_finalize(raw);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace

Status MigrateJobSchema(sqlite3* db, const std::string& path) {
  // BEGIN IMMEDIATE: two processes opening one old file must not both migrate it.
  if (Status s = ExecSqliteScript(db, "BEGIN IMMEDIATE", path); !s.ok()) return s;
  Status s = ApplyMigrations(db, path);
  if (s.ok()) s = ExecSqliteScript(db, "COMMIT", path);
  if (!s.ok() && !sqlite3_get_autocommit(db)) (void)ExecSqliteScript(db, "ROLLBACK", path);
  return s;
}

}  // namespace sorter::storage
