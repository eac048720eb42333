// Sweep bookkeeping in the SQLite job store (storage/job_store.h, "Sweeps"): parent and
// children created in one transaction, parents never leased, cancel cascading to the
// children, conditional finishing, listing by parent, and migration of a version-1 file.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "storage/job_store.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using test_util::TempDir;

constexpr int64_t kT0 = 1'700'000'000'000'000;  // an arbitrary "now", in microseconds
constexpr int64_t kLease = 30'000'000;          // 30 s

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

NewJob Job(const std::string& kind, const std::string& spec, const std::string& request_id = "") {
  NewJob j;
  j.tenant = "acme";
  j.kind = kind;
  j.request_id = request_id;
  j.label = spec;
  j.spec = spec;
  return j;
}

std::vector<NewJob> Children(int n) {
  std::vector<NewJob> out;
  for (int i = 0; i < n; ++i) out.push_back(Job("sorting", "child " + std::to_string(i)));
  return out;
}

// Runs SQL on the store's file through a connection of its own, as another process would.
void ExecSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err != nullptr ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << msg;
}

class SweepStoreTest : public ::testing::Test {
 protected:
  void SetUp() override { Open(); }
  void Open() {
    store_.reset();
    const Status s = OpenSqliteJobStore(path(), &store_);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }
  std::string path() const { return dir_.File("jobs.db"); }

  JobRecord MustCreateSweep(int children, const std::string& request_id = "") {
    JobRecord parent;
    bool created = false;
    const Status s = store_->CreateWithChildren(Job("sweep", "parent", request_id), Children(children), kT0,
                                                &parent, &created);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_TRUE(created);
    return parent;
  }
  std::vector<JobRecord> MustListChildren(const std::string& parent_id) {
    std::vector<JobRecord> children;
    const Status s = store_->ListChildren(parent_id, &children);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return children;
  }
  JobRecord MustGet(const std::string& id) {
    JobRecord r;
    const Status s = store_->GetById(id, &r);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return r;
  }
  std::optional<JobRecord> MustLease(int64_t now = kT0) {
    std::optional<JobRecord> leased;
    const Status s = store_->LeaseNext("w1", kLease, now, &leased);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return leased;
  }
  int CountAll() {
    ListFilter f;
    f.tenant = "acme";
    f.page_size = 1000;
    ListPage page;
    const Status s = store_->List(f, &page);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return static_cast<int>(page.jobs.size());
  }

  TempDir dir_;
  std::unique_ptr<JobStore> store_;
};

TEST_F(SweepStoreTest, CreatesParentAndChildrenTogether) {
  const JobRecord parent = MustCreateSweep(3);
  EXPECT_EQ(parent.state, JobState::kQueued);
  EXPECT_EQ(parent.child_count, 3);
  EXPECT_EQ(parent.parent_id, "");
  EXPECT_EQ(parent.point_index, -1);
  EXPECT_EQ(parent.kind, "sweep");
  EXPECT_EQ(parent.progress.detail, "0/3 points done");
  EXPECT_EQ(parent.progress.step_count, 3);

  const std::vector<JobRecord> children = MustListChildren(parent.id);
  ASSERT_EQ(children.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const JobRecord& c = children[static_cast<size_t>(i)];
    EXPECT_EQ(c.parent_id, parent.id);
    EXPECT_EQ(c.point_index, i);
    EXPECT_EQ(c.child_count, 0);
    EXPECT_EQ(c.tenant, "acme");
    EXPECT_EQ(c.kind, "sorting");
    EXPECT_EQ(c.spec, "child " + std::to_string(i));
    EXPECT_EQ(c.state, JobState::kQueued);
    EXPECT_EQ(c.create_time_us, parent.create_time_us);
    EXPECT_GT(c.seq, parent.seq);
  }
  EXPECT_EQ(CountAll(), 4);
}

// The open-children count the server asks at every point's end: QUEUED and RUNNING count,
// every terminal state does not, and another sweep's points never do.
TEST_F(SweepStoreTest, CountOpenChildrenCountsQueuedAndRunningOnly) {
  const JobRecord parent = MustCreateSweep(3);
  const JobRecord other = MustCreateSweep(2);
  int64_t open = -1;
  ASSERT_OK(store_->CountOpenChildren(parent.id, &open));
  EXPECT_EQ(open, 3);
  std::optional<JobRecord> a = MustLease(kT0 + 1);  // RUNNING still counts
  ASSERT_TRUE(a.has_value());
  ASSERT_EQ(a->parent_id, parent.id);
  ASSERT_OK(store_->CountOpenChildren(parent.id, &open));
  EXPECT_EQ(open, 3);
  ASSERT_OK(store_->Complete(a->id, a->lease_token, "a.h5", kT0 + 2));
  ASSERT_OK(store_->CountOpenChildren(parent.id, &open));
  EXPECT_EQ(open, 2);
  ASSERT_OK(store_->CountOpenChildren(other.id, &open));
  EXPECT_EQ(open, 2);
  EXPECT_EQ(store_->CountOpenChildren("", &open).code(), Status::Code::kInvalidArgument);
}

TEST_F(SweepStoreTest, AFailedChildInsertLeavesNothing) {
  MustCreateSweep(2);  // an existing sweep must survive the failed one untouched
  // Fault injection from outside the store: the third child's insert fails.
  ExecSql(path(),
          "CREATE TRIGGER fail_point_2 BEFORE INSERT ON jobs WHEN NEW.point_index = 2 "
          "BEGIN SELECT RAISE(ABORT, 'injected failure at point 2'); END;");
  JobRecord parent;
  bool created = true;
  const Status s = store_->CreateWithChildren(Job("sweep", "doomed"), Children(5), kT0, &parent, &created);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("injected failure at point 2"), std::string::npos) << s.ToString();
  EXPECT_EQ(CountAll(), 3) << "neither the parent nor children 0 and 1 may remain";
  std::vector<std::string> finishable;
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_TRUE(finishable.empty());

  ExecSql(path(), "DROP TRIGGER fail_point_2;");
  const JobRecord ok = MustCreateSweep(5);
  EXPECT_EQ(MustListChildren(ok.id).size(), 5u);
  EXPECT_EQ(CountAll(), 9);
}

TEST_F(SweepStoreTest, CreateValidatesChildrenBeforeWriting) {
  JobRecord parent;
  bool created = false;
  EXPECT_EQ(store_->CreateWithChildren(Job("sweep", "p"), {}, kT0, &parent, &created).code(),
            Status::Code::kInvalidArgument);
  std::vector<NewJob> children = Children(2);
  children[1].request_id = "child-key";
  EXPECT_EQ(store_->CreateWithChildren(Job("sweep", "p"), children, kT0, &parent, &created).code(),
            Status::Code::kInvalidArgument);
  children = Children(2);
  children[0].tenant = "other";
  EXPECT_EQ(store_->CreateWithChildren(Job("sweep", "p"), children, kT0, &parent, &created).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(CountAll(), 0);
}

TEST_F(SweepStoreTest, RepeatedRequestIdReturnsTheFirstSweep) {
  const JobRecord first = MustCreateSweep(2, "sweep-key");
  JobRecord again;
  bool created = true;
  ASSERT_OK(store_->CreateWithChildren(Job("sweep", "parent", "sweep-key"), Children(7), kT0 + 5, &again, &created));
  EXPECT_FALSE(created);
  EXPECT_EQ(again.id, first.id);
  EXPECT_EQ(again.child_count, 2);
  EXPECT_EQ(CountAll(), 3);
}

TEST_F(SweepStoreTest, ParentIsNeverLeasedAndStartsWithItsFirstChild) {
  const JobRecord parent = MustCreateSweep(2);
  const std::vector<JobRecord> children = MustListChildren(parent.id);
  std::optional<JobRecord> a = MustLease(kT0 + 10);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->id, children[0].id);
  JobRecord p = MustGet(parent.id);
  EXPECT_EQ(p.state, JobState::kRunning);
  EXPECT_EQ(p.start_time_us, kT0 + 10);
  EXPECT_EQ(p.lease_token, "");

  std::optional<JobRecord> b = MustLease(kT0 + 20);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->id, children[1].id);
  EXPECT_FALSE(MustLease(kT0 + 30).has_value()) << "only the parent is left, and it is not leasable";
  EXPECT_EQ(MustGet(parent.id).start_time_us, kT0 + 10) << "start is the first lease";

  // Long after every lease would have lapsed, the parent (no lease at all) is not expired.
  std::vector<std::string> expired;
  ASSERT_OK(store_->ExpireLeases(kT0 + 10 * kLease, &expired));
  EXPECT_EQ(std::set<std::string>(expired.begin(), expired.end()),
            (std::set<std::string>{children[0].id, children[1].id}));
  EXPECT_EQ(MustGet(parent.id).state, JobState::kRunning);

  // The parent's empty token never matches a fenced call.
  bool cancel = false;
  EXPECT_EQ(store_->Heartbeat(parent.id, "", 3, JobProgress{}, kLease, kT0, &cancel).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(store_->Complete(parent.id, "", "x.h5", kT0).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(store_->Fail(parent.id, "", 3, "no", kT0).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(MustGet(parent.id).state, JobState::kRunning);
}

TEST_F(SweepStoreTest, CancelOfTheParentCascadesToEveryLiveChild) {
  const JobRecord parent = MustCreateSweep(4);
  const std::vector<JobRecord> children = MustListChildren(parent.id);
  // Point 0 finished, point 1 running, points 2 and 3 queued.
  std::optional<JobRecord> first = MustLease();
  ASSERT_OK(store_->Fail(first->id, first->lease_token, 3, "bad", kT0 + 1));
  std::optional<JobRecord> running = MustLease(kT0 + 2);
  ASSERT_EQ(running->id, children[1].id);

  JobRecord out;
  ASSERT_OK(store_->RequestCancel("acme", parent.id, kT0 + 3, &out));
  EXPECT_TRUE(out.cancel_requested);
  EXPECT_EQ(out.state, JobState::kRunning) << "the parent ends once its running child has stopped";
  std::vector<JobRecord> now = MustListChildren(parent.id);
  EXPECT_EQ(now[0].state, JobState::kFailed) << "a finished child stays as it is";
  EXPECT_EQ(now[1].state, JobState::kRunning);
  EXPECT_TRUE(now[1].cancel_requested);
  EXPECT_EQ(now[2].state, JobState::kCancelled);
  EXPECT_EQ(now[3].state, JobState::kCancelled);
  EXPECT_EQ(now[2].end_time_us, kT0 + 3);
  EXPECT_FALSE(MustLease(kT0 + 4).has_value());

  bool cancel = false;
  ASSERT_OK(store_->Heartbeat(running->id, running->lease_token, 3, JobProgress{}, kLease, kT0 + 5, &cancel));
  EXPECT_TRUE(cancel);
  std::vector<std::string> finishable;
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_TRUE(finishable.empty());
  ASSERT_OK(store_->AcknowledgeCancel(running->id, running->lease_token, kT0 + 6));
  for (const JobRecord& c : MustListChildren(parent.id)) {
    EXPECT_TRUE(IsTerminal(c.state)) << "point " << c.point_index << " is " << JobStateName(c.state);
  }
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_EQ(finishable, std::vector<std::string>{parent.id});
  const JobRecord p = MustGet(parent.id);
  EXPECT_EQ(p.progress.detail, "4/4 points done");
  EXPECT_EQ(p.progress.fraction, 1.0);
}

TEST_F(SweepStoreTest, FinishParentOnlyOnceAndOnlyWhenEveryChildEnded) {
  const JobRecord parent = MustCreateSweep(2);
  bool finished = true;
  ASSERT_OK(store_->FinishParent(parent.id, JobState::kSucceeded, 0, "", "t.h5", kT0, &finished));
  EXPECT_FALSE(finished) << "both children are still queued";
  EXPECT_EQ(MustGet(parent.id).state, JobState::kQueued);

  for (int i = 0; i < 2; ++i) {
    std::optional<JobRecord> c = MustLease(kT0 + 1 + i);
    ASSERT_OK(store_->Complete(c->id, c->lease_token, c->id + ".h5", kT0 + 10 + i));
    EXPECT_EQ(MustGet(parent.id).progress.detail, std::to_string(i + 1) + "/2 points done");
  }
  ASSERT_OK(store_->FinishParent(parent.id, JobState::kFailed, 4, "1 of 2 points did not succeed", "t.h5", kT0 + 20,
                                 &finished));
  EXPECT_TRUE(finished);
  ASSERT_OK(store_->FinishParent(parent.id, JobState::kSucceeded, 0, "", "other.h5", kT0 + 30, &finished));
  EXPECT_FALSE(finished) << "a finished parent is final";
  const JobRecord p = MustGet(parent.id);
  EXPECT_EQ(p.state, JobState::kFailed);
  EXPECT_EQ(p.error_code, 4);
  EXPECT_EQ(p.error_message, "1 of 2 points did not succeed");
  EXPECT_EQ(p.result_file, "t.h5");
  EXPECT_EQ(p.end_time_us, kT0 + 20);
  EXPECT_EQ(p.stage, 5);
  std::vector<std::string> finishable;
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_TRUE(finishable.empty());
  EXPECT_EQ(store_->FinishParent(parent.id, JobState::kRunning, 0, "", "", kT0, &finished).code(),
            Status::Code::kInvalidArgument);
}

TEST_F(SweepStoreTest, ListPagesThroughOneParentsChildrenInPointOrder) {
  const JobRecord a = MustCreateSweep(5);
  JobRecord plain;
  bool created = false;
  ASSERT_OK(store_->Create(Job("adjustment", "plain"), kT0, &plain, &created));
  const JobRecord b = MustCreateSweep(3);

  ListFilter f;
  f.tenant = "acme";
  f.parent_id = a.id;
  f.page_size = 2;
  std::vector<int> points;
  int pages = 0;
  for (;;) {
    ListPage page;
    ASSERT_OK(store_->List(f, &page));
    ++pages;
    for (const JobRecord& r : page.jobs) {
      EXPECT_EQ(r.parent_id, a.id);
      points.push_back(r.point_index);
    }
    if (page.next_after_seq == 0) break;
    f.after_seq = page.next_after_seq;
  }
  EXPECT_EQ(points, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(pages, 3);

  // Combined with a state filter, and for another tenant (nothing).
  std::optional<JobRecord> leased = MustLease();
  ASSERT_EQ(leased->parent_id, a.id);
  f.after_seq = 0;
  f.page_size = 50;
  f.state = JobState::kQueued;
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 4u);
  f.state.reset();
  f.tenant = "other";
  ASSERT_OK(store_->List(f, &page));
  EXPECT_TRUE(page.jobs.empty());

  // Without a parent filter every job is listed, parents and children alike.
  EXPECT_EQ(CountAll(), 1 + 5 + 1 + 1 + 3);
  EXPECT_EQ(MustListChildren(b.id).size(), 3u);
}

// The jobs table as migration 1 created it, and a row as version-1 binaries wrote it.
constexpr const char* kVersion1Schema = R"sql(
CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, applied_at INTEGER NOT NULL);
INSERT INTO schema_migrations VALUES (1, 0);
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
INSERT INTO jobs (id, tenant, request_id, kind, spec, state, create_time_us, update_time_us, max_attempts,
                  progress_fraction, progress_detail)
  VALUES ('j00000000000000a1', 'acme', 'old-key', 'adjustment', X'0102', 1, 100, 100, 3, 0, '');
INSERT INTO jobs (id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts,
                  progress_fraction, progress_detail, attempts, start_time_us, worker_id, lease_token,
                  lease_expire_us)
  VALUES ('j00000000000000a2', 'acme', 'transport', X'03', 2, 200, 250, 3, 0.5, 'halfway', 1, 210, 'w0',
          'tok', 999);
)sql";

TEST(SweepStoreMigrationTest, MigratesAVersion1FileAndKeepsItsJobs) {
  TempDir dir;
  const std::string path = dir.File("v1.db");
  ExecSql(path, kVersion1Schema);

  std::unique_ptr<JobStore> store;
  ASSERT_OK(OpenSqliteJobStore(path, &store));
  JobRecord queued, running;
  ASSERT_OK(store->GetById("j00000000000000a1", &queued));
  EXPECT_EQ(queued.request_id, "old-key");
  EXPECT_EQ(queued.spec, std::string("\x01\x02"));
  EXPECT_EQ(queued.parent_id, "");
  EXPECT_EQ(queued.point_index, -1);
  EXPECT_EQ(queued.child_count, 0);
  ASSERT_OK(store->GetById("j00000000000000a2", &running));
  EXPECT_EQ(running.state, JobState::kRunning);
  EXPECT_EQ(running.progress.detail, "halfway") << "a plain job's progress is its own";
  EXPECT_EQ(running.progress.fraction, 0.5);
  EXPECT_EQ(running.lease_token, "tok");

  // The old jobs still flow: the queued one leases, the running one expires as before.
  std::optional<JobRecord> leased;
  ASSERT_OK(store->LeaseNext("w1", kLease, 1000, &leased));
  ASSERT_TRUE(leased.has_value());
  EXPECT_EQ(leased->id, "j00000000000000a1");
  std::vector<std::string> expired;
  ASSERT_OK(store->ExpireLeases(1000, &expired));
  EXPECT_EQ(expired, std::vector<std::string>{"j00000000000000a2"});

  // And sweeps work on the migrated file.
  JobRecord parent;
  bool created = false;
  ASSERT_OK(store->CreateWithChildren(Job("sweep", "p"), Children(2), 2000, &parent, &created));
  std::vector<JobRecord> children;
  ASSERT_OK(store->ListChildren(parent.id, &children));
  EXPECT_EQ(children.size(), 2u);
  store.reset();

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT MAX(version), COUNT(*) FROM schema_migrations", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 4);  // through version 4 (retention)
  EXPECT_EQ(sqlite3_column_int(st, 1), 4);
  sqlite3_finalize(st);
  sqlite3_close(db);

  // Reopening runs nothing again.
  ASSERT_OK(OpenSqliteJobStore(path, &store));
  ASSERT_OK(store->GetById(parent.id, &parent));
  EXPECT_EQ(parent.child_count, 2);
}

}  // namespace
}  // namespace sorter::storage
