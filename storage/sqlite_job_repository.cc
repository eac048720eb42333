// SQLite implementation of JobRepository. One connection guarded by one mutex: the store is
// shared by the server's request threads and its lease reaper, and SQLite serialises
// writers anyway, so a connection pool would buy nothing but lock contention.
#include "storage/sqlite_job_repository.h"

#include <sqlite3.h>

#include <condition_variable>
#include <initializer_list>
#include <cstdio>
#include <mutex>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "storage/sqlite_job_schema.h"
#include "storage/sqlite_statement.h"

namespace sorter::storage {
namespace {

// Column order must match ReadRow(). The last column is a parent's open children, counted
// by the same statement so that the row and the count describe one moment.
#define JOB_COLUMNS                                                                       \
  "id, seq, tenant, request_id, kind, label, priority, spec, state, stage, "              \
  "progress_fraction, progress_detail, progress_eta_seconds, progress_step_index, "       \
  "progress_step_count, create_time_us, start_time_us, end_time_us, update_time_us, "     \
  "attempts, lost_worker_attempts, failed_run_attempts, not_before_us, attempt_start_us, " \
  "max_wall_us, stop_reason, worker_id, lease_token, lease_expire_us, cancel_requested, "  \
  "error_code, error_message, result_file, parent_id, point_index, child_count, "         \
  "result_hash, cached_from, results_removed_us, "                                        \
  "CASE WHEN child_count > 0 THEN (SELECT COUNT(*) FROM jobs AS c "                       \
  "WHERE c.parent_id = jobs.id AND c.state IN (1, 2)) ELSE 0 END"

constexpr const char* kSelectById = "SELECT " JOB_COLUMNS " FROM jobs WHERE id = ?1";
constexpr const char* kSelectByRequest =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE tenant = ?1 AND request_id = ?2 AND request_id <> ''";
// Spelled out to imply the WHERE of the partial index jobs_result_cache, which holds only
// the rows that can serve the cache: every create with use_cache looks here.
constexpr const char* kSelectNewestSucceeded =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE tenant = ?1 AND result_hash = ?2 "
    "AND result_hash <> '' AND state = 3 AND child_count = 0 AND result_file <> '' "
    "ORDER BY seq DESC LIMIT 1";
// ?2 is a JSON array of the excluded tenants (json_each), so the statement text is fixed.
constexpr const char* kSelectNextLeasable =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE state = 1 AND child_count = 0 AND not_before_us <= ?1 "
    "AND tenant NOT IN (SELECT value FROM json_each(?2)) "
    "ORDER BY priority DESC, seq ASC LIMIT 1";
constexpr const char* kSelectLapsedLeases = "SELECT " JOB_COLUMNS
                                            " FROM jobs WHERE state = 2 AND child_count = 0 AND lease_expire_us < ?1"
                                            " ORDER BY seq ASC";
constexpr const char* kSelectPastWallLimit =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE state = 2 AND child_count = 0 "
    "AND (max_wall_us > 0 OR ?2 > 0) "
    "AND attempt_start_us + (CASE WHEN max_wall_us > 0 THEN max_wall_us ELSE ?2 END) < ?1 ORDER BY seq ASC";
constexpr const char* kSelectChildren =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE parent_id = ?1 ORDER BY point_index ASC";
constexpr const char* kSelectFinishableParents =
    "SELECT p.id FROM jobs AS p WHERE p.child_count > 0 AND p.state IN (1, 2) AND NOT EXISTS "
    "(SELECT 1 FROM jobs AS c WHERE c.parent_id = p.id AND c.state IN (1, 2)) ORDER BY p.seq ASC";
// One statement for every filter combination: NULL / '' disable a filter, so there is
// never a reason to splice anything into the SQL text.
constexpr const char* kSelectPage = "SELECT " JOB_COLUMNS
                                    " FROM jobs WHERE tenant = ?1 AND seq > ?2"
                                    " AND (?3 IS NULL OR state = ?3) AND (?4 = '' OR kind = ?4)"
                                    " AND (?6 = '' OR parent_id = ?6)"
                                    " ORDER BY seq ASC LIMIT ?5";
// Served by the jobs_parent index (parent_id, state) alone.
constexpr const char* kCountOpenChildren = "SELECT COUNT(*) FROM jobs WHERE parent_id = ?1 AND state IN (1, 2)";
constexpr const char* kCountQueuedNonParents =
    "SELECT COUNT(*) FROM jobs WHERE tenant = ?1 AND state = 1 AND child_count = 0";
constexpr const char* kCountRunningByTenant =
    "SELECT tenant, COUNT(*) FROM jobs WHERE state = 2 AND child_count = 0 GROUP BY tenant";
constexpr const char* kCountByState = "SELECT state, COUNT(*) FROM jobs GROUP BY state";
// Retention. A file's rows by name (the jobs_result_file index); the stored files grouped,
// a row that has not ended counting as never ended.
constexpr const char* kSelectByResultFile =
    "SELECT " JOB_COLUMNS " FROM jobs WHERE result_file = ?1 AND result_file <> '' ORDER BY seq ASC";
constexpr const char* kSelectStoredResults =
    "SELECT result_file, MIN(tenant), "
    "MAX(CASE WHEN state IN (3, 4, 5, 6) THEN end_time_us ELSE 9223372036854775807 END) AS last_end "
    "FROM jobs WHERE result_file <> '' AND results_removed_us = 0 GROUP BY result_file "
    "HAVING last_end <= ?1 ORDER BY last_end ASC, result_file ASC LIMIT ?2";

// Both writes bind by name (BindRow), so neither depends on a column order.
constexpr const char* kInsert =
    "INSERT INTO jobs (id, tenant, request_id, kind, label, priority, spec, state, stage, progress_fraction, "
    "progress_detail, progress_eta_seconds, progress_step_index, progress_step_count, create_time_us, "
    "start_time_us, end_time_us, update_time_us, attempts, lost_worker_attempts, failed_run_attempts, "
    "not_before_us, attempt_start_us, max_wall_us, stop_reason, worker_id, lease_token, lease_expire_us, "
    "cancel_requested, error_code, error_message, result_file, parent_id, point_index, child_count, "
    "result_hash, cached_from, results_removed_us) VALUES (:id, :tenant, :request_id, :kind, :label, :priority, :spec, :state, "
    ":stage, :progress_fraction, :progress_detail, :progress_eta_seconds, :progress_step_index, "
    ":progress_step_count, :create_time_us, :start_time_us, :end_time_us, :update_time_us, :attempts, "
    ":lost_worker_attempts, :failed_run_attempts, :not_before_us, :attempt_start_us, :max_wall_us, "
    ":stop_reason, :worker_id, :lease_token, :lease_expire_us, :cancel_requested, :error_code, "
    ":error_message, :result_file, :parent_id, :point_index, :child_count, :result_hash, :cached_from, "
    ":results_removed_us)";
constexpr const char* kUpdate =
    "UPDATE jobs SET state = :state, stage = :stage, progress_fraction = :progress_fraction, "
    "progress_detail = :progress_detail, progress_eta_seconds = :progress_eta_seconds, "
    "progress_step_index = :progress_step_index, progress_step_count = :progress_step_count, "
    "start_time_us = :start_time_us, end_time_us = :end_time_us, update_time_us = :update_time_us, "
    "attempts = :attempts, lost_worker_attempts = :lost_worker_attempts, "
    "failed_run_attempts = :failed_run_attempts, not_before_us = :not_before_us, "
    "attempt_start_us = :attempt_start_us, stop_reason = :stop_reason, worker_id = :worker_id, "
    "lease_token = :lease_token, lease_expire_us = :lease_expire_us, cancel_requested = :cancel_requested, "
    "error_code = :error_code, error_message = :error_message, result_file = :result_file, "
    "cached_from = :cached_from, result_hash = :result_hash, results_removed_us = :results_removed_us "
    "WHERE id = :id";

// BEGIN IMMEDIATE takes the write lock up front: a deferred transaction that reads and
// then writes can fail with SQLITE_BUSY at the write, past the busy handler's help.
constexpr const char* kBegin = "BEGIN IMMEDIATE";
constexpr const char* kCommit = "COMMIT";
constexpr const char* kRollback = "ROLLBACK";
constexpr const char* kSavepoint = "SAVEPOINT job_transaction";
constexpr const char* kRollbackToSavepoint = "ROLLBACK TO job_transaction";
constexpr const char* kReleaseSavepoint = "RELEASE job_transaction";

void ReadRow(const SqliteStatement& st, StoredJob* out) {
  JobRecord* r = &out->record;
  int c = 0;
  r->id = st.Text(c++);
  r->seq = st.Int64(c++);
  r->tenant = st.Text(c++);
  r->request_id = st.Text(c++);
  r->kind = st.Text(c++);
  r->label = st.Text(c++);
  r->priority = st.Int(c++);
  r->spec = st.Blob(c++);
  r->state = static_cast<JobState>(st.Int(c++));
  r->stage = st.Int(c++);
  r->progress.fraction = st.Double(c++);
  r->progress.detail = st.Text(c++);
  r->progress.eta_seconds = st.Double(c++);
  r->progress.step_index = st.Int64(c++);
  r->progress.step_count = st.Int64(c++);
  r->create_time_us = st.Int64(c++);
  r->start_time_us = st.Int64(c++);
  r->end_time_us = st.Int64(c++);
  r->update_time_us = st.Int64(c++);
  r->attempts = st.Int(c++);
  r->lost_worker_attempts = st.Int(c++);
  r->failed_run_attempts = st.Int(c++);
  r->not_before_us = st.Int64(c++);
  r->attempt_start_us = st.Int64(c++);
  r->max_wall_us = st.Int64(c++);
  r->stop_reason = static_cast<StopReason>(st.Int(c++));
  r->worker_id = st.Text(c++);
  r->lease_token = st.Text(c++);
  r->lease_expire_us = st.Int64(c++);
  r->cancel_requested = st.Int(c++) != 0;
  r->error_code = st.Int(c++);
  r->error_message = st.Text(c++);
  r->result_file = st.Text(c++);
  r->parent_id = st.Text(c++);
  r->point_index = st.Int(c++);
  r->child_count = st.Int(c++);
  r->result_hash = st.Text(c++);
  r->cached_from = st.Text(c++);
  r->results_removed_us = st.Int64(c++);
  out->open_children = st.Int64(c++);
}

void BindRow(SqliteStatement& st, const JobRecord& r) {
  st.BindNamed(":id", r.id);
  st.BindNamed(":tenant", r.tenant);
  st.BindNamed(":request_id", r.request_id);
  st.BindNamed(":kind", r.kind);
  st.BindNamed(":label", r.label);
  st.BindNamed(":priority", r.priority);
  st.BindNamedBlob(":spec", r.spec);
  st.BindNamed(":state", static_cast<int>(r.state));
  st.BindNamed(":stage", r.stage);
  st.BindNamed(":progress_fraction", r.progress.fraction);
  st.BindNamed(":progress_detail", r.progress.detail);
  st.BindNamed(":progress_eta_seconds", r.progress.eta_seconds);
  st.BindNamed(":progress_step_index", r.progress.step_index);
  st.BindNamed(":progress_step_count", r.progress.step_count);
  st.BindNamed(":create_time_us", r.create_time_us);
  st.BindNamed(":start_time_us", r.start_time_us);
  st.BindNamed(":end_time_us", r.end_time_us);
  st.BindNamed(":update_time_us", r.update_time_us);
  st.BindNamed(":attempts", r.attempts);
  st.BindNamed(":lost_worker_attempts", r.lost_worker_attempts);
  st.BindNamed(":failed_run_attempts", r.failed_run_attempts);
  st.BindNamed(":not_before_us", r.not_before_us);
  st.BindNamed(":attempt_start_us", r.attempt_start_us);
  st.BindNamed(":max_wall_us", r.max_wall_us);
  st.BindNamed(":stop_reason", static_cast<int>(r.stop_reason));
  st.BindNamed(":worker_id", r.worker_id);
  st.BindNamed(":lease_token", r.lease_token);
  st.BindNamed(":lease_expire_us", r.lease_expire_us);
  st.BindNamed(":cancel_requested", r.cancel_requested ? 1 : 0);
  st.BindNamed(":error_code", r.error_code);
  st.BindNamed(":error_message", r.error_message);
  st.BindNamed(":result_file", r.result_file);
  st.BindNamed(":parent_id", r.parent_id);
  st.BindNamed(":point_index", r.point_index);
  st.BindNamed(":child_count", r.child_count);
  st.BindNamed(":result_hash", r.result_hash);
  st.BindNamed(":cached_from", r.cached_from);
  st.BindNamed(":results_removed_us", r.results_removed_us);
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

// The repository whose transaction body runs on this thread: a body that opened another
// transaction would wait for its own batch forever.
thread_local const void* running_body_of = nullptr;

class SqliteJobRepository final : public JobRepository {
 public:
  ~SqliteJobRepository() override {
    for (auto& [sql, st] : cache_) sqlite3_finalize(st);
    // close_v2 so that a leaked statement cannot keep the handle (and the file) open.
    if (db_ != nullptr) sqlite3_close_v2(db_);
  }

  Status Open(const std::string& path, const SqliteStoreOptions& options) {
    const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    path_ = path;
    const int rc =
        sqlite3_open_v2(path.c_str(), &db_, flags, options.vfs_name.empty() ? nullptr : options.vfs_name.c_str());
    if (rc != SQLITE_OK) return Err(rc, "open");
    sqlite3_extended_result_codes(db_, 1);
    // Before anything else touches the file, so that even the journal-mode switch waits
    // for another process instead of failing with SQLITE_BUSY.
    sqlite3_busy_timeout(db_, 5000);

    std::string mode;
    if (Status s = QuerySqliteText(db_, "PRAGMA journal_mode=WAL", path_, &mode); !s.ok()) return s;
    if (mode != "wal" && path != ":memory:" && !path.empty()) {
      return Status::IoError("sqlite: " + path + ": cannot enable WAL journal (got '" + mode + "')");
    }
    const char* synchronous = options.unsafe_no_fsync ? "PRAGMA synchronous=OFF" : "PRAGMA synchronous=FULL";
    for (const char* pragma : {synchronous, "PRAGMA foreign_keys=ON"}) {
      if (Status s = ExecSqliteScript(db_, pragma, path_); !s.ok()) return s;
    }
    return MigrateJobSchema(db_, path_);
  }

  // Group commit. Every acknowledged write must be on disk (synchronous=FULL: each COMMIT
  // is an fdatasync of the WAL, ~0.5 ms here), and the store has one writer, so one
  // transaction per call caps CreateJob at ~1/(SQL + fsync) whatever the number of
  // clients (about 1,100/s measured, p99 45 ms with 16 clients). Instead, transactions
  // that arrive while a commit is in flight wait; the first of them to run next takes every
  // waiting one into ONE SQLite transaction, each body inside its own savepoint (a body that
  // fails, e.g. a create refused by its quota, rolls back only itself), and one COMMIT
  // answers them all. No caller is answered before the commit that covers its writes, so
  // durability is unchanged; the bodies run one after another in arrival order, so a batch
  // behaves exactly like the same transactions one after another.
  Status InTransaction(const std::function<Status()>& body) override {
    if (running_body_of == this) return Status::Internal("job repository: a transaction inside a transaction");
    PendingTransaction me{&body};
    std::unique_lock lock(batch_mu_);
    pending_.push_back(&me);
    while (!me.done) {
      if (batch_running_) {
        batch_cv_.wait(lock);
        continue;
      }
      batch_running_ = true;
      std::vector<PendingTransaction*> batch;
      batch.swap(pending_);
      lock.unlock();
      RunBatch(batch);
      lock.lock();
      for (PendingTransaction* p : batch) p->done = true;
      batch_running_ = false;
      batch_cv_.notify_all();
    }
    return me.status;
  }

  Status Insert(const JobRecord& row, int64_t* seq) override {
    std::lock_guard lock(mu_);
    if (Status s = RequireTransaction("insert job"); !s.ok()) return s;
    sqlite3_stmt* raw = nullptr;
    if (Status s = Prepare(kInsert, &raw); !s.ok()) return s;
    SqliteStatement st(raw);
    BindRow(st, row);
    const int rc = st.Step();
    if (rc == SQLITE_CONSTRAINT_UNIQUE || rc == SQLITE_CONSTRAINT_PRIMARYKEY) {
      return Status::AlreadyExists(Err(rc, "insert job").message());
    }
    if (rc != SQLITE_DONE) return Err(rc, "insert job");
    *seq = sqlite3_last_insert_rowid(db_);
    return Status::Ok();
  }

  Status Update(const JobRecord& row) override {
    std::lock_guard lock(mu_);
    if (Status s = RequireTransaction("update job"); !s.ok()) return s;
    sqlite3_stmt* raw = nullptr;
    if (Status s = Prepare(kUpdate, &raw); !s.ok()) return s;
    SqliteStatement st(raw);
    BindRow(st, row);
    if (const int rc = st.Step(); rc != SQLITE_DONE) return Err(rc, "update job");
    if (sqlite3_changes(db_) == 0) return Status::NotFound("job " + row.id + " not found");
    return Status::Ok();
  }

  Status FindById(const std::string& id, StoredJob* out, bool* found) override {
    return SelectOne(kSelectById, "select job", {id}, out, found);
  }

  Status FindByRequestId(const std::string& tenant, const std::string& request_id, StoredJob* out,
                         bool* found) override {
    return SelectOne(kSelectByRequest, "select job by request id", {tenant, request_id}, out, found);
  }

  Status FindNewestSucceeded(const std::string& tenant, const std::string& result_hash, StoredJob* out,
                             bool* found) override {
    return SelectOne(kSelectNewestSucceeded, "look up the result cache", {tenant, result_hash}, out, found);
  }

  Status FindNextLeasable(int64_t now_us, const std::vector<std::string>& excluded_tenants, StoredJob* out,
                          bool* found) override {
    return SelectOne(
        kSelectNextLeasable, "select next queued job",
        [&](SqliteStatement& st) {
          st.Bind(1, now_us);
          st.Bind(2, JsonStringArray(excluded_tenants));
        },
        out, found);
  }

  Status ListLapsedLeases(int64_t now_us, std::vector<StoredJob>* out) override {
    return SelectAll(kSelectLapsedLeases, "select expired leases", [&](SqliteStatement& st) { st.Bind(1, now_us); }, out);
  }

  Status ListPastWallLimit(int64_t default_max_wall_us, int64_t now_us, std::vector<StoredJob>* out) override {
    return SelectAll(
        kSelectPastWallLimit, "select overdue jobs",
        [&](SqliteStatement& st) {
          st.Bind(1, now_us);
          st.Bind(2, default_max_wall_us);
        },
        out);
  }

  Status ListChildren(const std::string& parent_id, std::vector<StoredJob>* out) override {
    return SelectAll(kSelectChildren, "list children", BindTexts({parent_id}), out);
  }

  Status ListByResultFile(const std::string& result_file, std::vector<StoredJob>* out) override {
    return SelectAll(kSelectByResultFile, "list jobs by result file", BindTexts({result_file}), out);
  }

  Status ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) override {
    out->clear();
    return Query(
        kSelectStoredResults, "list stored results",
        [&](SqliteStatement& st) {
          st.Bind(1, ended_before_us);
          st.Bind(2, limit > 0 ? limit : -1);  // LIMIT -1: none
        },
        [&](const SqliteStatement& st) {
          out->push_back({st.Text(0), st.Text(1), st.Int64(2)});
          return true;
        });
  }

  Status ListFinishableParentIds(std::vector<std::string>* ids) override {
    ids->clear();
    return Query(
        kSelectFinishableParents, "list finishable parents", [](SqliteStatement&) {},
        [&](const SqliteStatement& st) {
          ids->push_back(st.Text(0));
          return true;
        });
  }

  Status ListPage(const ListFilter& filter, int limit, std::vector<StoredJob>* out) override {
    return SelectAll(
        kSelectPage, "list jobs",
        [&](SqliteStatement& st) {
          st.Bind(1, filter.tenant);
          st.Bind(2, filter.after_seq);
          if (filter.state.has_value()) {
            st.Bind(3, static_cast<int>(*filter.state));
          } else {
            st.BindNull(3);
          }
          st.Bind(4, filter.kind);
          st.Bind(5, limit);
          st.Bind(6, filter.parent_id);
        },
        out);
  }

  Status CountOpenChildren(const std::string& parent_id, int64_t* open) override {
    return Count(kCountOpenChildren, "count open children", parent_id, open);
  }

  Status CountQueuedNonParents(const std::string& tenant, int64_t* count) override {
    return Count(kCountQueuedNonParents, "count queued jobs", tenant, count);
  }

  Status CountRunningNonParentsByTenant(std::map<std::string, int64_t>* out) override {
    out->clear();
    return Query(
        kCountRunningByTenant, "count running jobs", [](SqliteStatement&) {},
        [&](const SqliteStatement& st) {
          (*out)[st.Text(0)] = st.Int64(1);
          return true;
        });
  }

  Status CountByState(std::map<JobState, int64_t>* out) override {
    out->clear();
    return Query(
        kCountByState, "count jobs by state", [](SqliteStatement&) {},
        [&](const SqliteStatement& st) {
          (*out)[static_cast<JobState>(st.Int(0))] = st.Int64(1);
          return true;
        });
  }

 private:
  // One caller of InTransaction waiting for its group commit.
  struct PendingTransaction {
    const std::function<Status()>* body;
    Status status = Status::Ok();
    bool done = false;
  };

  void RunBatch(const std::vector<PendingTransaction*>& batch) {
    // Whatever ends the SQLite transaction early takes every body of the batch with it.
    auto fail_all = [&](const Status& s) {
      if (!sqlite3_get_autocommit(db_)) (void)Exec(kRollback);
      for (PendingTransaction* p : batch) p->status = s;
    };
    std::lock_guard lock(mu_);
    if (Status s = Exec(kBegin); !s.ok()) return fail_all(s);
    for (PendingTransaction* p : batch) {
      if (Status s = Exec(kSavepoint); !s.ok()) return fail_all(s);
      running_body_of = this;
      p->status = (*p->body)();
      running_body_of = nullptr;
      if (!p->status.ok()) {
        if (Status s = Exec(kRollbackToSavepoint); !s.ok()) return fail_all(s);
      }
      if (Status s = Exec(kReleaseSavepoint); !s.ok()) return fail_all(s);
    }
    if (Status s = Exec(kCommit); !s.ok()) return fail_all(s);
  }

  Status RequireTransaction(std::string_view what) const {
    if (!sqlite3_get_autocommit(db_)) return Status::Ok();
    return Status::Internal("job repository: " + std::string(what) + " outside a transaction");
  }

  // Runs `sql` after `bind`, handing each row to `row` until it returns false.
  Status Query(const char* sql, std::string_view what, const std::function<void(SqliteStatement&)>& bind,
               const std::function<bool(const SqliteStatement&)>& row) {
    std::lock_guard lock(mu_);
    sqlite3_stmt* raw = nullptr;
    if (Status s = Prepare(sql, &raw); !s.ok()) return s;
    SqliteStatement st(raw);
    bind(st);
    int rc;
    while ((rc = st.Step()) == SQLITE_ROW) {
      if (!row(st)) return Status::Ok();
    }
    return rc == SQLITE_DONE ? Status::Ok() : Err(rc, what);
  }

  // Binds ?1, ?2, ... to `texts`, which must outlive the query.
  static std::function<void(SqliteStatement&)> BindTexts(std::initializer_list<std::string_view> texts) {
    return [texts = std::vector<std::string_view>(texts)](SqliteStatement& st) {
      int i = 1;
      for (std::string_view t : texts) st.Bind(i++, t);
    };
  }

  Status SelectOne(const char* sql, std::string_view what, std::initializer_list<std::string_view> texts,
                   StoredJob* out, bool* found) {
    return SelectOne(sql, what, BindTexts(texts), out, found);
  }

  Status SelectOne(const char* sql, std::string_view what, const std::function<void(SqliteStatement&)>& bind,
                   StoredJob* out, bool* found) {
    *found = false;
    return Query(sql, what, bind, [&](const SqliteStatement& st) {
      ReadRow(st, out);
      *found = true;
      return false;
    });
  }

  Status SelectAll(const char* sql, std::string_view what, const std::function<void(SqliteStatement&)>& bind,
                   std::vector<StoredJob>* out) {
    out->clear();
    return Query(sql, what, bind, [&](const SqliteStatement& st) {
      ReadRow(st, &out->emplace_back());
      return true;
    });
  }

  Status Count(const char* sql, std::string_view what, const std::string& key, int64_t* count) {
    *count = 0;
    return Query(
        sql, what, BindTexts({key}),
        [&](const SqliteStatement& st) {
          *count = st.Int64(0);
          return false;
        });
  }

  // Transaction control; the statements are cached like any other.
  Status Exec(const char* sql) {
    sqlite3_stmt* raw = nullptr;
    if (Status s = Prepare(sql, &raw); !s.ok()) return s;
    SqliteStatement st(raw);
    const int rc = st.Step();
    return rc == SQLITE_DONE ? Status::Ok() : Err(rc, sql);
  }

  Status Prepare(const char* sql, sqlite3_stmt** out) {
    if (const auto it = cache_.find(sql); it != cache_.end()) {
      *out = it->second;
      return Status::Ok();
    }
    const int rc = sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, out, nullptr);
    if (rc != SQLITE_OK) return Err(rc, std::string("prepare ") + sql);
    cache_.emplace(sql, *out);
    return Status::Ok();
  }

  Status Err(int rc, std::string_view what) const { return SqliteError(db_, rc, path_ + ": " + std::string(what)); }

  // Recursive: a transaction body runs with the connection held by its batch and calls the
  // row operations, which take it again.
  std::recursive_mutex mu_;
  // Group commit (InTransaction): guards the waiting list; never held while mu_ is waited on.
  std::mutex batch_mu_;
  std::condition_variable batch_cv_;
  std::vector<PendingTransaction*> pending_;
  bool batch_running_ = false;
  std::string path_;
  sqlite3* db_ = nullptr;
  // Keyed by the address of the SQL constant; every SQL string used is a literal.
  std::unordered_map<const char*, sqlite3_stmt*> cache_;
};

}  // namespace

Status OpenSqliteJobRepository(const std::string& path, const SqliteStoreOptions& options,
                               std::unique_ptr<JobRepository>* out) {
  auto repository = std::make_unique<SqliteJobRepository>();
  if (Status s = repository->Open(path, options); !s.ok()) return s;
  *out = std::move(repository);
  return Status::Ok();
}

}  // namespace sorter::storage
