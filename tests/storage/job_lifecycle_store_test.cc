// The job lifecycle in the SQLite job store (storage/job_store.h, docs/job-lifecycle.md):
// retries counted apart with backoff, the dead-letter state, Retry, wall-time stops, the
// result cache, the queued and running quotas, and the migration of a version-2 file. Real
// SQLite files in a temp folder; the clock is the tests' own.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "storage/job_store.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using test_util::TempDir;

constexpr int64_t kT0 = 1'700'000'000'000'000;  // an arbitrary "now", in microseconds
constexpr int64_t kLease = 30'000'000;          // 30 s
constexpr int64_t kSecond = 1'000'000;

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

constexpr int kUnavailable = static_cast<int>(Status::Code::kUnavailable);
constexpr int kIoError = static_cast<int>(Status::Code::kIoError);

NewJob MakeJob(const std::string& tenant, const std::string& request_id = "", const std::string& hash = "") {
  NewJob j;
  j.tenant = tenant;
  j.request_id = request_id;
  j.kind = "adjustment";
  j.spec = "spec " + request_id;
  j.result_hash = hash;
  return j;
}

RetryPolicy Policy(int lost, int failed, int64_t base_us, int64_t max_us) {
  RetryPolicy p;
  p.max_lost_worker_attempts = lost;
  p.max_failed_run_attempts = failed;
  p.backoff_base_us = base_us;
  p.max_backoff_us = max_us;
  return p;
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

class LifecycleStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = OpenSqliteJobStore(dir_.File("jobs.db"), &store_);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }

  JobRecord MustCreate(const NewJob& j, int64_t now = kT0) {
    JobRecord r;
    bool created = false;
    const Status s = store_->Create(j, now, &r, &created);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_TRUE(created);
    return r;
  }
  std::optional<JobRecord> Lease(const std::string& worker, int64_t now, const LeaseLimits& limits = {}) {
    std::optional<JobRecord> leased;
    const Status s = store_->LeaseNext(worker, kLease, now, &leased, limits);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return leased;
  }
  JobRecord MustLease(const std::string& worker, int64_t now, const LeaseLimits& limits = {}) {
    std::optional<JobRecord> leased = Lease(worker, now, limits);
    EXPECT_TRUE(leased.has_value()) << "nothing leased at " << now;
    return leased.value_or(JobRecord{});
  }
  JobRecord MustGet(const std::string& id) {
    JobRecord r;
    const Status s = store_->GetById(id, &r);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return r;
  }
  // Runs a job to SUCCEEDED with `file` as its result.
  JobRecord MustSucceed(const NewJob& j, const std::string& file, int64_t now = kT0) {
    const JobRecord created = MustCreate(j, now);
    const JobRecord leased = MustLease("w", now);
    EXPECT_EQ(leased.id, created.id);
    const Status s = store_->Complete(leased.id, leased.lease_token, file, now + 1);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return MustGet(created.id);
  }

  TempDir dir_;
  std::unique_ptr<JobStore> store_;
};

TEST(RetryBackoff, DoublesFromTheBaseUpToTheCap) {
  const RetryPolicy p = Policy(5, 5, 10 * kSecond, 60 * kSecond);
  EXPECT_EQ(RetryBackoffMicros(p, 0), 0);
  EXPECT_EQ(RetryBackoffMicros(p, 1), 10 * kSecond);
  EXPECT_EQ(RetryBackoffMicros(p, 2), 20 * kSecond);
  EXPECT_EQ(RetryBackoffMicros(p, 3), 40 * kSecond);
  EXPECT_EQ(RetryBackoffMicros(p, 4), 60 * kSecond);
  EXPECT_EQ(RetryBackoffMicros(p, 1000), 60 * kSecond) << "no overflow";
  EXPECT_EQ(RetryBackoffMicros(Policy(5, 5, 0, 60 * kSecond), 3), 0);
  const RetryPolicy huge = Policy(5, 5, int64_t{1} << 60, std::numeric_limits<int64_t>::max());
  EXPECT_EQ(RetryBackoffMicros(huge, 70), std::numeric_limits<int64_t>::max());
}

TEST_F(LifecycleStoreTest, TransientFailureRequeuesWithBackoffAndKeepsTheError) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const RetryPolicy policy = Policy(5, 3, 10 * kSecond, 600 * kSecond);
  const JobRecord l1 = MustLease("w1", kT0);
  JobState to = JobState::kRunning;
  ASSERT_OK(store_->FailTransient(job.id, l1.lease_token, kIoError, "disk full", policy, kT0 + 5, &to));
  EXPECT_EQ(to, JobState::kQueued);
  JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kQueued);
  EXPECT_EQ(r.failed_run_attempts, 1);
  EXPECT_EQ(r.lost_worker_attempts, 0);
  EXPECT_EQ(r.not_before_us, kT0 + 5 + 10 * kSecond);
  EXPECT_EQ(r.error_code, kIoError) << "a queued retry shows why it is one";
  EXPECT_EQ(r.error_message, "disk full");
  EXPECT_TRUE(r.lease_token.empty());
  EXPECT_TRUE(r.worker_id.empty());
  EXPECT_EQ(r.end_time_us, 0);

  // The old token is fenced off, and the job waits for its not_before.
  EXPECT_EQ(store_->FailTransient(job.id, l1.lease_token, kIoError, "again", policy, kT0 + 6, &to).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_FALSE(Lease("w2", r.not_before_us - 1).has_value());
  const JobRecord l2 = MustLease("w2", r.not_before_us);
  EXPECT_EQ(l2.attempts, 2);
  EXPECT_EQ(l2.not_before_us, 0);
  EXPECT_EQ(l2.attempt_start_us, r.not_before_us);

  // The second retry waits twice as long.
  const int64_t t2 = r.not_before_us + 100;
  ASSERT_OK(store_->FailTransient(job.id, l2.lease_token, kUnavailable, "db busy", policy, t2, &to));
  EXPECT_EQ(to, JobState::kQueued);
  r = MustGet(job.id);
  EXPECT_EQ(r.failed_run_attempts, 2);
  EXPECT_EQ(r.not_before_us, t2 + 20 * kSecond);
  EXPECT_EQ(r.error_message, "db busy");

  // The third transient failure uses up max_failed_run_attempts = 3: DEAD_LETTER.
  const JobRecord l3 = MustLease("w3", r.not_before_us);
  const int64_t t3 = r.not_before_us + 1;
  ASSERT_OK(store_->FailTransient(job.id, l3.lease_token, kIoError, "disk full", policy, t3, &to));
  EXPECT_EQ(to, JobState::kDeadLetter);
  r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kDeadLetter);
  EXPECT_TRUE(IsTerminal(r.state));
  EXPECT_EQ(r.failed_run_attempts, 3);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(r.error_code, kIoError);
  EXPECT_EQ(r.error_message,
            "the run failed 3 times with a transient error (max_failed_run_attempts = 3); last error: disk full");
  EXPECT_EQ(r.end_time_us, t3);
  EXPECT_FALSE(Lease("w4", kT0 + 3600 * kSecond).has_value());
}

TEST_F(LifecycleStoreTest, LostWorkersAndFailedRunsAreCountedApart) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const RetryPolicy policy = Policy(2, 2, 1 * kSecond, 600 * kSecond);
  std::vector<JobTransition> t;

  // A lost worker: backoff from the lost-worker counter.
  const JobRecord l1 = MustLease("w1", kT0);
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, l1.lease_expire_us + 1, &t));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].state, JobState::kQueued);
  EXPECT_EQ(t[0].not_before_us, l1.lease_expire_us + 1 + kSecond);
  JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.lost_worker_attempts, 1);
  EXPECT_EQ(r.failed_run_attempts, 0);
  EXPECT_EQ(r.not_before_us, t[0].not_before_us);
  EXPECT_FALSE(Lease("w", r.not_before_us - 1).has_value());

  // A failed run: its own counter starts at 1, so its backoff is the base again.
  const JobRecord l2 = MustLease("w2", r.not_before_us);
  JobState to;
  ASSERT_OK(store_->FailTransient(job.id, l2.lease_token, kUnavailable, "flaky", policy, r.not_before_us + 1, &to));
  EXPECT_EQ(to, JobState::kQueued);
  r = MustGet(job.id);
  EXPECT_EQ(r.lost_worker_attempts, 1);
  EXPECT_EQ(r.failed_run_attempts, 1);
  EXPECT_EQ(r.not_before_us, l2.attempt_start_us + 1 + kSecond);

  // The second lost worker reaches max_lost_worker_attempts = 2 although only 1 run failed;
  // the dead letter keeps the last run's error.
  const JobRecord l3 = MustLease("w3", r.not_before_us);
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, l3.lease_expire_us + 1, &t));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].state, JobState::kDeadLetter);
  r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kDeadLetter);
  EXPECT_EQ(r.lost_worker_attempts, 2);
  EXPECT_EQ(r.failed_run_attempts, 1);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(r.error_code, kUnavailable);
  EXPECT_EQ(r.error_message,
            "the worker was lost 2 times (its lease expired; max_lost_worker_attempts = 2); last error: flaky");
}

TEST_F(LifecycleStoreTest, PermanentFailureIsNeverRetried) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord l = MustLease("w1", kT0);
  ASSERT_OK(store_->Fail(job.id, l.lease_token, static_cast<int>(Status::Code::kFailedPrecondition),
                         "the flight integration produced NaN", kT0 + 1));
  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.failed_run_attempts, 0);
  EXPECT_FALSE(Lease("w2", kT0 + 3600 * kSecond).has_value());
}

TEST_F(LifecycleStoreTest, ATransientFailureOfAJobAskedToStopEndsIt) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord l = MustLease("w1", kT0);
  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 1, &r));
  JobState to;
  ASSERT_OK(store_->FailTransient(job.id, l.lease_token, kIoError, "disk full", RetryPolicy{}, kT0 + 2, &to));
  EXPECT_EQ(to, JobState::kFailed);
  r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.error_message, "disk full");
  EXPECT_EQ(r.failed_run_attempts, 0);
}

TEST_F(LifecycleStoreTest, RetryQueuesADeadLetterAgainWithCountersResetAndAttemptsKept) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const RetryPolicy policy = Policy(1, 5, 0, 0);
  const JobRecord l = MustLease("w1", kT0);
  std::vector<JobTransition> t;
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, l.lease_expire_us + 1, &t));
  ASSERT_EQ(MustGet(job.id).state, JobState::kDeadLetter);

  JobRecord r;
  EXPECT_EQ(store_->Retry("globex", job.id, kT0 + 10, &r).code(), Status::Code::kNotFound) << "another tenant's";
  EXPECT_EQ(store_->Retry("acme", "j0000000000000000", kT0 + 10, &r).code(), Status::Code::kNotFound);
  ASSERT_OK(store_->Retry("acme", job.id, kT0 + 10 * kSecond, &r));
  EXPECT_EQ(r.state, JobState::kQueued);
  EXPECT_EQ(r.lost_worker_attempts, 0);
  EXPECT_EQ(r.failed_run_attempts, 0);
  EXPECT_EQ(r.attempts, 1) << "the total is kept";
  EXPECT_EQ(r.error_code, 0);
  EXPECT_EQ(r.error_message, "");
  EXPECT_EQ(r.not_before_us, 0);
  EXPECT_EQ(r.end_time_us, 0);
  EXPECT_EQ(r.update_time_us, kT0 + 10 * kSecond);
  const JobRecord again = MustLease("w2", kT0 + 10 * kSecond);
  EXPECT_EQ(again.id, job.id);
  EXPECT_EQ(again.attempts, 2);

  // FAILED can be retried too; nothing else can.
  ASSERT_OK(store_->Fail(job.id, again.lease_token, 3, "bad", kT0 + 11 * kSecond));
  ASSERT_OK(store_->Retry("acme", job.id, kT0 + 12 * kSecond, &r));
  EXPECT_EQ(r.state, JobState::kQueued);
  Status s = store_->Retry("acme", job.id, kT0, &r);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(s.message().find("is QUEUED"), std::string::npos) << s.message();
  const JobRecord running = MustLease("w3", kT0 + 12 * kSecond);
  EXPECT_EQ(store_->Retry("acme", job.id, kT0, &r).code(), Status::Code::kFailedPrecondition);
  ASSERT_OK(store_->Complete(job.id, running.lease_token, "x.h5", kT0 + 13 * kSecond));
  s = store_->Retry("acme", job.id, kT0, &r);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(s.message().find("is SUCCEEDED"), std::string::npos) << s.message();
  const JobRecord cancelled = MustCreate(MakeJob("acme", "c"));
  ASSERT_OK(store_->RequestCancel("acme", cancelled.id, kT0, &r));
  EXPECT_EQ(store_->Retry("acme", cancelled.id, kT0, &r).code(), Status::Code::kFailedPrecondition);
}

TEST_F(LifecycleStoreTest, WallTimeStopEndsFailedWhenTheWorkerAcknowledges) {
  NewJob j = MakeJob("acme", "own");
  j.max_wall_us = 60 * kSecond;
  const JobRecord own = MustCreate(j);
  const JobRecord other = MustCreate(MakeJob("acme", "default"));
  const JobRecord l1 = MustLease("w1", kT0);
  const JobRecord l2 = MustLease("w2", kT0);
  ASSERT_EQ(l1.id, own.id);
  EXPECT_EQ(l1.attempt_start_us, kT0);

  std::vector<std::string> stopped;
  ASSERT_OK(store_->StopOverdue(0, kT0 + 60 * kSecond, &stopped));  // at the limit, not past it
  EXPECT_TRUE(stopped.empty());
  ASSERT_OK(store_->StopOverdue(0, kT0 + 61 * kSecond, &stopped));  // no default: only the job's own limit
  EXPECT_EQ(stopped, std::vector<std::string>{own.id});
  ASSERT_OK(store_->StopOverdue(0, kT0 + 62 * kSecond, &stopped));
  EXPECT_TRUE(stopped.empty()) << "asked once";

  JobRecord r = MustGet(own.id);
  EXPECT_EQ(r.state, JobState::kRunning);
  EXPECT_TRUE(r.cancel_requested);
  EXPECT_EQ(r.stop_reason, StopReason::kWallTime);
  // The heartbeat says stop, and no longer extends the lease.
  bool cancel = false;
  ASSERT_OK(store_->Heartbeat(own.id, l1.lease_token, 3, JobProgress{}, kLease, kT0 + 63 * kSecond, &cancel));
  EXPECT_TRUE(cancel);
  EXPECT_EQ(MustGet(own.id).lease_expire_us, l1.lease_expire_us);
  ASSERT_OK(store_->AcknowledgeCancel(own.id, l1.lease_token, kT0 + 64 * kSecond));
  r = MustGet(own.id);
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.stop_reason, StopReason::kWallTime);
  EXPECT_EQ(r.error_code, kUnavailable);
  EXPECT_EQ(r.error_message,
            "the run exceeded its wall-time limit of 60 s (spec.max_wall_seconds); it was stopped and is not retried");
  EXPECT_EQ(r.end_time_us, kT0 + 64 * kSecond);
  EXPECT_FALSE(Lease("w3", kT0 + 3600 * kSecond).has_value()) << "not retried";

  // The server default applies to a job without its own limit.
  ASSERT_OK(store_->StopOverdue(90 * kSecond, kT0 + 89 * kSecond, &stopped));
  EXPECT_TRUE(stopped.empty());
  ASSERT_OK(store_->StopOverdue(90 * kSecond, kT0 + 91 * kSecond, &stopped));
  EXPECT_EQ(stopped, std::vector<std::string>{other.id});
  EXPECT_NE(MustGet(other.id).error_message.find("90 s (sorterd --max-job-wall-seconds)"), std::string::npos);
  (void)l2;
}

TEST_F(LifecycleStoreTest, WallTimeStopWithoutAcknowledgementEndsFailedWhenTheLeaseLapses) {
  NewJob j = MakeJob("acme", "r");
  j.max_wall_us = 5 * kSecond;
  const JobRecord job = MustCreate(j);
  const JobRecord l = MustLease("w1", kT0);
  std::vector<std::string> stopped;
  ASSERT_OK(store_->StopOverdue(0, kT0 + 6 * kSecond, &stopped));
  ASSERT_EQ(stopped.size(), 1u);
  // The worker keeps heartbeating but never stops: the lease still lapses.
  bool cancel = false;
  ASSERT_OK(store_->Heartbeat(job.id, l.lease_token, 3, JobProgress{}, kLease, kT0 + 20 * kSecond, &cancel));
  EXPECT_TRUE(cancel);
  std::vector<JobTransition> t;
  ASSERT_OK(store_->ReclaimExpiredLeases(RetryPolicy{}, l.lease_expire_us + 1, &t));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].state, JobState::kFailed);
  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.stop_reason, StopReason::kWallTime);
  EXPECT_EQ(r.lost_worker_attempts, 0) << "a stop is no lost worker";
  EXPECT_NE(r.error_message.find("wall-time limit of 5 s"), std::string::npos) << r.error_message;
}

TEST_F(LifecycleStoreTest, WallTimeIsCountedPerAttemptAndSparesJobsAlreadyCancelled) {
  NewJob j = MakeJob("acme", "r");
  j.max_wall_us = 10 * kSecond;
  const JobRecord job = MustCreate(j);
  const JobRecord l1 = MustLease("w1", kT0);
  std::vector<JobTransition> t;
  ASSERT_OK(store_->ReclaimExpiredLeases(Policy(5, 5, 0, 0), l1.lease_expire_us + 1, &t));
  const int64_t t2 = l1.lease_expire_us + 2;
  const JobRecord l2 = MustLease("w2", t2);
  std::vector<std::string> stopped;
  ASSERT_OK(store_->StopOverdue(0, t2 + 9 * kSecond, &stopped));
  EXPECT_TRUE(stopped.empty()) << "the new attempt has its own 10 s";

  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, t2 + 9 * kSecond, &r));
  ASSERT_OK(store_->StopOverdue(0, t2 + 11 * kSecond, &stopped));
  EXPECT_TRUE(stopped.empty()) << "already asked to stop by its client";
  ASSERT_OK(store_->AcknowledgeCancel(job.id, l2.lease_token, t2 + 12 * kSecond));
  EXPECT_EQ(MustGet(job.id).state, JobState::kCancelled);
}

TEST_F(LifecycleStoreTest, ResultCacheServesTheSameTenantsSucceededJob) {
  const JobRecord source = MustSucceed(MakeJob("acme", "a", "hash-1"), "a.h5");
  ASSERT_EQ(source.state, JobState::kSucceeded);
  EXPECT_EQ(source.result_hash, "hash-1");

  NewJob again = MakeJob("acme", "b", "hash-1");
  again.use_cache = true;
  const JobRecord hit = MustCreate(again, kT0 + 100);
  EXPECT_NE(hit.id, source.id);
  EXPECT_EQ(hit.state, JobState::kSucceeded);
  EXPECT_EQ(hit.cached_from, source.id);
  EXPECT_EQ(hit.result_file, "a.h5");
  EXPECT_EQ(hit.progress.fraction, 1.0);
  EXPECT_EQ(hit.stage, 5);
  EXPECT_EQ(hit.attempts, 0);
  EXPECT_EQ(hit.start_time_us, 0) << "it never ran";
  EXPECT_EQ(hit.end_time_us, kT0 + 100);
  EXPECT_FALSE(Lease("w", kT0 + 200).has_value()) << "nothing queued";

  // A hit on a hit names the job that ran.
  NewJob third = MakeJob("acme", "c", "hash-1");
  third.use_cache = true;
  EXPECT_EQ(MustCreate(third).cached_from, source.id);

  // Never across tenants, never without use_cache, never for another hash or no hash.
  NewJob globex = MakeJob("globex", "a", "hash-1");
  globex.use_cache = true;
  EXPECT_EQ(MustCreate(globex).state, JobState::kQueued);
  EXPECT_EQ(MustCreate(MakeJob("acme", "d", "hash-1")).state, JobState::kQueued) << "skip_cache";
  NewJob other = MakeJob("acme", "e", "hash-2");
  other.use_cache = true;
  EXPECT_EQ(MustCreate(other).state, JobState::kQueued);
  NewJob none = MakeJob("acme", "f", "");
  none.use_cache = true;
  EXPECT_EQ(MustCreate(none).state, JobState::kQueued);
}

TEST_F(LifecycleStoreTest, OnlySucceededJobsServeTheCache) {
  const JobRecord failing = MustCreate(MakeJob("acme", "a", "h"));
  const JobRecord l = MustLease("w", kT0);
  ASSERT_OK(store_->Fail(failing.id, l.lease_token, 3, "bad", kT0 + 1));
  NewJob again = MakeJob("acme", "b", "h");
  again.use_cache = true;
  const JobRecord queued = MustCreate(again);
  EXPECT_EQ(queued.state, JobState::kQueued);
  EXPECT_EQ(queued.cached_from, "");
  // And a queued or running twin is not waited for: the cache serves finished results only.
  NewJob twin = MakeJob("acme", "c", "h");
  twin.use_cache = true;
  EXPECT_EQ(MustCreate(twin).state, JobState::kQueued);
}

TEST_F(LifecycleStoreTest, SweepPointsAreServedFromTheCacheOneByOne) {
  MustSucceed(MakeJob("acme", "p1", "point-1"), "p1.h5");
  NewJob parent = MakeJob("acme", "sweep", "");
  parent.kind = "sweep";
  parent.use_cache = true;
  std::vector<NewJob> children = {MakeJob("", "", "point-0"), MakeJob("", "", "point-1"), MakeJob("", "", "point-2")};
  JobRecord p;
  bool created = false;
  ASSERT_OK(store_->CreateWithChildren(parent, children, kT0 + 10, &p, &created));
  EXPECT_TRUE(created);
  EXPECT_EQ(p.state, JobState::kQueued);
  EXPECT_EQ(p.progress.step_index, 1) << "one point is done already";
  std::vector<JobRecord> kids;
  ASSERT_OK(store_->ListChildren(p.id, &kids));
  ASSERT_EQ(kids.size(), 3u);
  EXPECT_EQ(kids[0].state, JobState::kQueued);
  EXPECT_EQ(kids[1].state, JobState::kSucceeded);
  EXPECT_EQ(kids[1].result_file, "p1.h5");
  EXPECT_FALSE(kids[1].cached_from.empty());
  EXPECT_EQ(kids[2].state, JobState::kQueued);
  EXPECT_EQ(kids[1].result_hash, "point-1");
  EXPECT_EQ(p.result_hash, "") << "a sweep is cached by its points";
}

TEST_F(LifecycleStoreTest, QueuedQuotaRefusesNamingLimitAndUse) {
  NewJob j = MakeJob("acme", "a");
  j.max_queued_jobs = 2;
  MustCreate(j);
  j.request_id = "b";
  MustCreate(j);
  j.request_id = "c";
  JobRecord r;
  bool created = true;
  Status s = store_->Create(j, kT0, &r, &created);
  EXPECT_EQ(s.code(), Status::Code::kResourceExhausted);
  EXPECT_EQ(s.message(), "quota max_queued_jobs of tenant acme: limit 2, in use 2, this job needs 1 more");
  // A repeated request_id is answered before the quota.
  j.request_id = "a";
  ASSERT_OK(store_->Create(j, kT0, &r, &created));
  EXPECT_FALSE(created);
  bool found = false;
  JobRecord by_request;
  ASSERT_OK(store_->GetByRequestId("acme", "a", &by_request, &found));
  EXPECT_TRUE(found);
  EXPECT_EQ(by_request.id, r.id);
  ASSERT_OK(store_->GetByRequestId("globex", "a", &by_request, &found));
  EXPECT_FALSE(found);
  // Another tenant has its own count; a running job is no longer queued.
  NewJob other = MakeJob("globex", "x");
  other.max_queued_jobs = 1;
  MustCreate(other);
  MustLease("w", kT0);  // acme's first job
  j.request_id = "c";
  ASSERT_OK(store_->Create(j, kT0, &r, &created));
  EXPECT_TRUE(created);

  // A sweep needs one slot per point that is not served from the cache; its parent needs none.
  NewJob parent = MakeJob("acme", "sweep");
  parent.max_queued_jobs = 4;
  parent.kind = "sweep";
  s = store_->CreateWithChildren(parent, {MakeJob(""), MakeJob(""), MakeJob("")}, kT0, &r, &created);
  EXPECT_EQ(s.code(), Status::Code::kResourceExhausted);
  EXPECT_EQ(s.message(), "quota max_queued_jobs of tenant acme: limit 4, in use 2, this job needs 3 more");
  ASSERT_OK(store_->CreateWithChildren(parent, {MakeJob(""), MakeJob("")}, kT0, &r, &created));
  EXPECT_TRUE(created);
  EXPECT_EQ(r.state, JobState::kQueued);
}

TEST_F(LifecycleStoreTest, ACacheHitNeedsNoQueuedSlot) {
  MustSucceed(MakeJob("acme", "a", "h"), "a.h5");
  NewJob filler = MakeJob("acme", "f");
  MustCreate(filler);
  NewJob hit = MakeJob("acme", "b", "h");
  hit.use_cache = true;
  hit.max_queued_jobs = 1;
  EXPECT_EQ(MustCreate(hit).state, JobState::kSucceeded);
}

TEST_F(LifecycleStoreTest, ConcurrentCreatesNeverOvershootTheQueuedQuota) {
  constexpr int kThreads = 8, kPerThread = 10, kLimit = 13;
  std::atomic<int> accepted{0}, refused{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        NewJob j = MakeJob("acme", "t" + std::to_string(t) + "-" + std::to_string(i));
        j.max_queued_jobs = kLimit;
        JobRecord r;
        bool created = false;
        const Status s = store_->Create(j, kT0, &r, &created);
        if (s.ok() && created) {
          ++accepted;
        } else if (s.code() == Status::Code::kResourceExhausted) {
          ++refused;
        } else {
          ++other;
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(accepted.load(), kLimit);
  EXPECT_EQ(refused.load(), kThreads * kPerThread - kLimit);
  EXPECT_EQ(other.load(), 0);
  ListFilter f;
  f.tenant = "acme";
  f.state = JobState::kQueued;
  f.page_size = 1000;
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), static_cast<size_t>(kLimit));
}

TEST_F(LifecycleStoreTest, RunningLimitHoldsQueuedWorkBackInsteadOfRefusingIt) {
  NewJob a = MakeJob("acme", "a1");
  a.priority = 5;  // acme's jobs come first...
  const JobRecord a1 = MustCreate(a);
  a.request_id = "a2";
  const JobRecord a2 = MustCreate(a);
  const JobRecord g1 = MustCreate(MakeJob("globex", "g1"));
  LeaseLimits limits;
  limits.max_running_per_tenant["acme"] = 1;

  EXPECT_EQ(MustLease("w1", kT0, limits).id, a1.id);
  // ...but acme is at its limit: globex's job is leased, acme's second waits.
  EXPECT_EQ(MustLease("w2", kT0, limits).id, g1.id);
  EXPECT_FALSE(Lease("w3", kT0, limits).has_value());
  EXPECT_EQ(MustGet(a2.id).state, JobState::kQueued);
  // Without limits it would have gone.
  const JobRecord l1 = MustGet(a1.id);
  ASSERT_OK(store_->Complete(a1.id, l1.lease_token, "a1.h5", kT0 + 1));
  EXPECT_EQ(MustLease("w3", kT0 + 2, limits).id, a2.id) << "a slot is free again";
}

TEST_F(LifecycleStoreTest, ConcurrentLeasesRespectTheRunningLimit) {
  for (int i = 0; i < 20; ++i) MustCreate(MakeJob("acme", std::to_string(i)));
  LeaseLimits limits;
  limits.max_running_per_tenant["acme"] = 3;
  std::atomic<int> leased{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < 6; ++w) {
    threads.emplace_back([&, w] {
      for (int i = 0; i < 5; ++i) {
        std::optional<JobRecord> r;
        if (store_->LeaseNext("w" + std::to_string(w), kLease, kT0, &r, limits).ok() && r.has_value()) ++leased;
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(leased.load(), 3);
}

TEST_F(LifecycleStoreTest, RetryOfASweepRequeuesItsFailedPointsAndReopensIt) {
  NewJob parent = MakeJob("acme", "sweep");
  parent.kind = "sweep";
  JobRecord p;
  bool created = false;
  ASSERT_OK(store_->CreateWithChildren(parent, {MakeJob(""), MakeJob(""), MakeJob("")}, kT0, &p, &created));
  const RetryPolicy dead_at_once = Policy(1, 1, 0, 0);
  // Point 0 succeeds, point 1 fails for good, point 2 is dead-lettered.
  std::vector<JobRecord> leased;
  for (int i = 0; i < 3; ++i) leased.push_back(MustLease("w", kT0 + 1));
  ASSERT_OK(store_->Complete(leased[0].id, leased[0].lease_token, "p0.h5", kT0 + 2));
  ASSERT_OK(store_->Fail(leased[1].id, leased[1].lease_token, 3, "bad point", kT0 + 2));
  JobState to;
  ASSERT_OK(store_->FailTransient(leased[2].id, leased[2].lease_token, kIoError, "disk", dead_at_once, kT0 + 2, &to));
  EXPECT_EQ(to, JobState::kDeadLetter);
  bool finished = false;
  ASSERT_OK(store_->FinishParent(p.id, JobState::kFailed, 3, "2 of 3 points did not succeed", "p-sweep.h5", kT0 + 3,
                                 &finished));
  ASSERT_TRUE(finished);

  JobRecord r;
  ASSERT_OK(store_->Retry("acme", p.id, kT0 + 4, &r));
  EXPECT_EQ(r.state, JobState::kQueued);
  EXPECT_EQ(r.result_file, "") << "the old table is no result of the live sweep";
  EXPECT_EQ(r.error_message, "");
  EXPECT_EQ(r.progress.step_index, 1) << "point 0 stays done";
  std::vector<JobRecord> kids;
  ASSERT_OK(store_->ListChildren(p.id, &kids));
  EXPECT_EQ(kids[0].state, JobState::kSucceeded);
  EXPECT_EQ(kids[1].state, JobState::kQueued);
  EXPECT_EQ(kids[2].state, JobState::kQueued);
  EXPECT_EQ(kids[2].failed_run_attempts, 0);
  // Leasing a point starts the sweep again.
  const JobRecord again = MustLease("w", kT0 + 5);
  EXPECT_EQ(again.parent_id, p.id);
  EXPECT_EQ(MustGet(p.id).state, JobState::kRunning);
}

TEST_F(LifecycleStoreTest, RetryOfAPointReopensItsEndedSweepUnlessItWasCancelled) {
  NewJob parent = MakeJob("acme", "sweep");
  parent.kind = "sweep";
  JobRecord p;
  bool created = false;
  ASSERT_OK(store_->CreateWithChildren(parent, {MakeJob(""), MakeJob("")}, kT0, &p, &created));
  const JobRecord c0 = MustLease("w", kT0);
  const JobRecord c1 = MustLease("w", kT0);
  ASSERT_OK(store_->Fail(c0.id, c0.lease_token, 3, "bad", kT0 + 1));
  ASSERT_OK(store_->Complete(c1.id, c1.lease_token, "c1.h5", kT0 + 1));
  bool finished = false;
  ASSERT_OK(store_->FinishParent(p.id, JobState::kFailed, 3, "1 of 2", "p.h5", kT0 + 2, &finished));
  JobRecord r;
  ASSERT_OK(store_->Retry("acme", c0.id, kT0 + 3, &r));
  EXPECT_EQ(r.state, JobState::kQueued);
  EXPECT_EQ(MustGet(p.id).state, JobState::kQueued) << "the sweep is live again";
  std::vector<std::string> finishable;
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_TRUE(finishable.empty());

  // Point 0 succeeds this time; the reopened sweep is finishable again.
  const JobRecord c0_again = MustLease("w", kT0 + 4);
  ASSERT_EQ(c0_again.id, c0.id);
  ASSERT_OK(store_->Complete(c0.id, c0_again.lease_token, "c0.h5", kT0 + 5));
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_EQ(finishable, std::vector<std::string>{p.id});

  // A cancelled sweep stays cancelled: its points cannot be retried.
  JobRecord q;
  ASSERT_OK(store_->CreateWithChildren(MakeJob("acme", "sweep2"), {MakeJob("")}, kT0, &q, &created));
  const JobRecord d0 = MustLease("w", kT0);
  ASSERT_OK(store_->RequestCancel("acme", q.id, kT0 + 1, &r));
  ASSERT_OK(store_->Fail(d0.id, d0.lease_token, 3, "bad", kT0 + 2));
  ASSERT_OK(store_->FinishParent(q.id, JobState::kCancelled, 1, "cancelled", "", kT0 + 3, &finished));
  const Status s = store_->Retry("acme", d0.id, kT0 + 4, &r);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(s.message().find("cancelled"), std::string::npos) << s.message();
}

TEST_F(LifecycleStoreTest, ParentCountsADeadLetteredChildAsEnded) {
  NewJob parent = MakeJob("acme", "sweep");
  JobRecord p;
  bool created = false;
  ASSERT_OK(store_->CreateWithChildren(parent, {MakeJob("")}, kT0, &p, &created));
  const JobRecord c = MustLease("w", kT0);
  std::vector<JobTransition> t;
  ASSERT_OK(store_->ReclaimExpiredLeases(Policy(1, 1, 0, 0), c.lease_expire_us + 1, &t));
  ASSERT_EQ(MustGet(c.id).state, JobState::kDeadLetter);
  EXPECT_EQ(MustGet(p.id).progress.step_index, 1);
  std::vector<std::string> finishable;
  ASSERT_OK(store_->ListFinishableParents(&finishable));
  EXPECT_EQ(finishable, std::vector<std::string>{p.id});
  std::map<JobState, int64_t> counts;
  ASSERT_OK(store_->CountByState(&counts));
  EXPECT_EQ(counts[JobState::kDeadLetter], 1);
  EXPECT_STREQ(JobStateName(JobState::kDeadLetter), "DEAD_LETTER");
}

TEST_F(LifecycleStoreTest, LifecycleFieldsSurviveReopen) {
  NewJob j = MakeJob("acme", "r", "hash");
  j.max_wall_us = 42 * kSecond;
  const JobRecord job = MustCreate(j);
  const JobRecord l = MustLease("w", kT0);
  JobState to;
  ASSERT_OK(store_->FailTransient(job.id, l.lease_token, kIoError, "disk", Policy(5, 5, kSecond, kSecond), kT0 + 1, &to));
  store_.reset();
  ASSERT_OK(OpenSqliteJobStore(dir_.File("jobs.db"), &store_));
  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.max_wall_us, 42 * kSecond);
  EXPECT_EQ(r.result_hash, "hash");
  EXPECT_EQ(r.failed_run_attempts, 1);
  EXPECT_EQ(r.not_before_us, kT0 + 1 + kSecond);
  EXPECT_EQ(r.attempt_start_us, kT0);
}

// The jobs table as migrations 1 and 2 left it, with a row in every state version-2
// binaries could write.
constexpr const char* kVersion2Schema = R"sql(
CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, applied_at INTEGER NOT NULL);
INSERT INTO schema_migrations VALUES (1, 0), (2, 0);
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
ALTER TABLE jobs ADD COLUMN parent_id   TEXT    NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN point_index INTEGER NOT NULL DEFAULT -1;
ALTER TABLE jobs ADD COLUMN child_count INTEGER NOT NULL DEFAULT 0 CHECK (child_count >= 0);
CREATE INDEX jobs_parent ON jobs (parent_id, state);
INSERT INTO jobs (seq, id, tenant, request_id, kind, spec, state, create_time_us, update_time_us, max_attempts, attempts)
  VALUES (10, 'j00000000000000a1', 'acme', 'old-key', 'adjustment', X'0102', 1, 100, 100, 3, 2);
INSERT INTO jobs (seq, id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts,
                  progress_fraction, progress_detail, attempts, start_time_us, worker_id, lease_token,
                  lease_expire_us)
  VALUES (11, 'j00000000000000a2', 'acme', 'transport', X'03', 2, 200, 250, 3, 0.5, 'halfway', 2, 210, 'w0',
          'tok', 999);
INSERT INTO jobs (seq, id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts, attempts,
                  start_time_us, end_time_us, result_file)
  VALUES (12, 'j00000000000000a3', 'acme', 'adjustment', X'04', 3, 300, 350, 3, 1, 310, 350, 'a3.h5');
INSERT INTO jobs (seq, id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts, attempts,
                  error_code, error_message, end_time_us)
  VALUES (13, 'j00000000000000a4', 'globex', 'adjustment', X'05', 4, 400, 450, 3, 3, 8,
          'lease expired after 3 attempts (worker lost)', 450);
INSERT INTO jobs (seq, id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts, child_count)
  VALUES (14, 'j00000000000000p1', 'acme', 'sweep', X'06', 1, 500, 500, 3, 1);
INSERT INTO jobs (seq, id, tenant, kind, spec, state, create_time_us, update_time_us, max_attempts, parent_id,
                  point_index)
  VALUES (15, 'j00000000000000c1', 'acme', 'sorting', X'07', 5, 500, 510, 3, 'j00000000000000p1', 0);
)sql";

TEST(LifecycleMigrationTest, MigratesAVersion2FileAndKeepsEveryJob) {
  TempDir dir;
  const std::string path = dir.File("v2.db");
  ExecSql(path, kVersion2Schema);

  std::unique_ptr<JobStore> store;
  ASSERT_OK(OpenSqliteJobStore(path, &store));
  JobRecord r;
  ASSERT_OK(store->GetById("j00000000000000a1", &r));
  EXPECT_EQ(r.seq, 10);
  EXPECT_EQ(r.state, JobState::kQueued);
  EXPECT_EQ(r.request_id, "old-key");
  EXPECT_EQ(r.spec, std::string("\x01\x02"));
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.lost_worker_attempts, 2) << "a queued row's lapsed leases so far";
  EXPECT_EQ(r.failed_run_attempts, 0);
  EXPECT_EQ(r.not_before_us, 0);
  EXPECT_EQ(r.max_wall_us, 0);
  EXPECT_EQ(r.result_hash, "");
  ASSERT_OK(store->GetById("j00000000000000a2", &r));
  EXPECT_EQ(r.state, JobState::kRunning);
  EXPECT_EQ(r.lost_worker_attempts, 1) << "the running attempt is not lost (yet)";
  EXPECT_EQ(r.attempt_start_us, 250);
  EXPECT_EQ(r.progress.detail, "halfway");
  EXPECT_EQ(r.lease_token, "tok");
  ASSERT_OK(store->GetById("j00000000000000a3", &r));
  EXPECT_EQ(r.state, JobState::kSucceeded);
  EXPECT_EQ(r.result_file, "a3.h5");
  EXPECT_EQ(r.lost_worker_attempts, 0);
  ASSERT_OK(store->GetById("j00000000000000a4", &r));
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.error_message, "lease expired after 3 attempts (worker lost)");
  ASSERT_OK(store->GetById("j00000000000000p1", &r));
  EXPECT_EQ(r.child_count, 1);
  EXPECT_EQ(r.progress.step_index, 1);

  // The old jobs flow through the new rules: the running one is a lost worker, retried
  // with backoff; the old FAILED job can be retried; the sweep is finishable.
  std::vector<JobTransition> t;
  ASSERT_OK(store->ReclaimExpiredLeases(Policy(5, 5, 1000, 1000), 1000, &t));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].id, "j00000000000000a2");
  EXPECT_EQ(t[0].state, JobState::kQueued);
  ASSERT_OK(store->GetById("j00000000000000a2", &r));
  EXPECT_EQ(r.lost_worker_attempts, 2);
  EXPECT_EQ(r.not_before_us, 2000);
  ASSERT_OK(store->Retry("globex", "j00000000000000a4", 2000, &r));
  EXPECT_EQ(r.state, JobState::kQueued);
  std::vector<std::string> finishable;
  ASSERT_OK(store->ListFinishableParents(&finishable));
  EXPECT_EQ(finishable, std::vector<std::string>{"j00000000000000p1"});

  // New rows continue the sequence, may be DEAD_LETTER (the rebuilt CHECK) and use the cache.
  NewJob j = MakeJob("acme", "new", "h");
  JobRecord created;
  bool was_created = false;
  ASSERT_OK(store->Create(j, 3000, &created, &was_created));
  EXPECT_GT(created.seq, 15);
  std::optional<JobRecord> leased;
  ASSERT_OK(store->LeaseNext("w", kLease, 3000, &leased));
  ASSERT_TRUE(leased.has_value());
  EXPECT_EQ(leased->id, "j00000000000000a1") << "oldest first, as before";
  ASSERT_OK(store->ReclaimExpiredLeases(Policy(1, 1, 0, 0), 3000 + kLease + 1, &t));
  ASSERT_OK(store->GetById("j00000000000000a1", &r));
  EXPECT_EQ(r.state, JobState::kDeadLetter);
  JobRecord dup;
  ASSERT_OK(store->Create(MakeJob("acme", "old-key"), 4000, &dup, &was_created));
  EXPECT_FALSE(was_created) << "the idempotency index survived the rebuild";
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
  std::set<std::string> indexes;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type = 'index' AND tbl_name = 'jobs'", -1,
                               &st, nullptr),
            SQLITE_OK);
  while (sqlite3_step(st) == SQLITE_ROW) indexes.insert(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
  sqlite3_finalize(st);
  for (const char* name : {"jobs_tenant_request", "jobs_queue", "jobs_tenant_seq", "jobs_parent", "jobs_tenant_state",
                           "jobs_result_cache"}) {
    EXPECT_EQ(indexes.count(name), 1u) << name;
  }
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM sqlite_master WHERE name = 'jobs_v3'", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 0) << "the temporary table is gone";
  sqlite3_finalize(st);
  sqlite3_close(db);

  // Reopening runs nothing again.
  ASSERT_OK(OpenSqliteJobStore(path, &store));
  ASSERT_OK(store->GetById("j00000000000000c1", &r));
  EXPECT_EQ(r.state, JobState::kCancelled);
}

}  // namespace
}  // namespace sorter::storage
