#include "storage/job_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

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

// Not std::regex: with -fsanitize, GCC 12 reports a false -Wmaybe-uninitialized inside
// it, which -Werror turns into a build failure.
bool IsLowerHex(const std::string& s, size_t offset, size_t digits) {
  if (s.size() != offset + digits) return false;
  return std::all_of(s.begin() + static_cast<std::ptrdiff_t>(offset), s.end(),
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

NewJob MakeJob(const std::string& tenant, const std::string& request_id = "",
               const std::string& kind = "adjustment", int priority = 0) {
  NewJob j;
  j.tenant = tenant;
  j.request_id = request_id;
  j.kind = kind;
  j.label = "label of " + request_id;
  j.priority = priority;
  // Serialized protobuf is binary: embedded NUL and high bytes must survive.
  j.spec = std::string("spec\0\xff\x01", 7) + request_id;
  return j;
}

void ExpectSameRecord(const JobRecord& a, const JobRecord& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.tenant, b.tenant);
  EXPECT_EQ(a.request_id, b.request_id);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.priority, b.priority);
  EXPECT_EQ(a.spec, b.spec);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.stage, b.stage);
  EXPECT_EQ(a.progress.fraction, b.progress.fraction);
  EXPECT_EQ(a.progress.detail, b.progress.detail);
  EXPECT_EQ(a.progress.eta_seconds, b.progress.eta_seconds);
  EXPECT_EQ(a.progress.step_index, b.progress.step_index);
  EXPECT_EQ(a.progress.step_count, b.progress.step_count);
  EXPECT_EQ(a.create_time_us, b.create_time_us);
  EXPECT_EQ(a.start_time_us, b.start_time_us);
  EXPECT_EQ(a.end_time_us, b.end_time_us);
  EXPECT_EQ(a.update_time_us, b.update_time_us);
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_EQ(a.lost_worker_attempts, b.lost_worker_attempts);
  EXPECT_EQ(a.failed_run_attempts, b.failed_run_attempts);
  EXPECT_EQ(a.not_before_us, b.not_before_us);
  EXPECT_EQ(a.attempt_start_us, b.attempt_start_us);
  EXPECT_EQ(a.max_wall_us, b.max_wall_us);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  EXPECT_EQ(a.worker_id, b.worker_id);
  EXPECT_EQ(a.lease_token, b.lease_token);
  EXPECT_EQ(a.lease_expire_us, b.lease_expire_us);
  EXPECT_EQ(a.cancel_requested, b.cancel_requested);
  EXPECT_EQ(a.error_code, b.error_code);
  EXPECT_EQ(a.error_message, b.error_message);
  EXPECT_EQ(a.result_file, b.result_file);
  EXPECT_EQ(a.result_hash, b.result_hash);
  EXPECT_EQ(a.cached_from, b.cached_from);
}

class JobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override { Reopen(); }

  void Reopen() {
    store_.reset();
    const Status s = OpenSqliteJobStore(db_path(), &store_);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }

  std::string db_path() const { return dir_.File("jobs.db"); }

  JobRecord MustCreate(const NewJob& j, int64_t now = kT0) {
    JobRecord r;
    bool created = false;
    const Status s = store_->Create(j, now, &r, &created);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_TRUE(created);
    return r;
  }

  JobRecord MustLease(const std::string& worker, int64_t now) {
    std::optional<JobRecord> leased;
    const Status s = store_->LeaseNext(worker, kLease, now, &leased);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_TRUE(leased.has_value());
    return leased.value_or(JobRecord{});
  }

  JobRecord MustGet(const std::string& id) {
    JobRecord r;
    const Status s = store_->GetById(id, &r);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return r;
  }

  TempDir dir_;
  std::unique_ptr<JobStore> store_;
};

TEST_F(JobStoreTest, CreateThenGetReturnsAllFields) {
  const NewJob j = MakeJob("acme", "req-1", "adjustment", 7);
  const JobRecord created = MustCreate(j);
  EXPECT_TRUE(created.id.starts_with("j") && IsLowerHex(created.id, 1, 16)) << created.id;
  EXPECT_GT(created.seq, 0);
  EXPECT_EQ(created.tenant, "acme");
  EXPECT_EQ(created.request_id, "req-1");
  EXPECT_EQ(created.kind, "adjustment");
  EXPECT_EQ(created.label, j.label);
  EXPECT_EQ(created.priority, 7);
  EXPECT_EQ(created.spec, j.spec);
  EXPECT_EQ(created.state, JobState::kQueued);
  EXPECT_EQ(created.create_time_us, kT0);
  EXPECT_EQ(created.update_time_us, kT0);
  EXPECT_EQ(created.start_time_us, 0);
  EXPECT_EQ(created.attempts, 0);
  EXPECT_EQ(created.lost_worker_attempts, 0);
  EXPECT_EQ(created.failed_run_attempts, 0);
  EXPECT_EQ(created.not_before_us, 0);
  EXPECT_TRUE(created.lease_token.empty());

  JobRecord got;
  ASSERT_OK(store_->Get("acme", created.id, &got));
  ExpectSameRecord(got, created);
  ASSERT_OK(store_->GetById(created.id, &got));
  ExpectSameRecord(got, created);
}

TEST_F(JobStoreTest, OtherTenantSeesNotFound) {
  const JobRecord r = MustCreate(MakeJob("acme", "req-1"));
  JobRecord got;
  EXPECT_EQ(store_->Get("globex", r.id, &got).code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->Get("acme", "j0000000000000000", &got).code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->GetById("j0000000000000000", &got).code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->RequestCancel("globex", r.id, kT0, &got).code(), Status::Code::kNotFound);
  EXPECT_EQ(MustGet(r.id).state, JobState::kQueued);

  ListFilter f;
  f.tenant = "globex";
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_TRUE(page.jobs.empty());
}

TEST_F(JobStoreTest, CreateValidatesInput) {
  JobRecord r;
  bool created = true;
  EXPECT_EQ(store_->Create(MakeJob(""), kT0, &r, &created).code(), Status::Code::kInvalidArgument);
  NewJob j = MakeJob("acme");
  j.max_wall_us = -1;
  EXPECT_EQ(store_->Create(j, kT0, &r, &created).code(), Status::Code::kInvalidArgument);
}

TEST_F(JobStoreTest, CreateIsIdempotentPerTenantAndRequestId) {
  const JobRecord first = MustCreate(MakeJob("acme", "req-1"));

  NewJob again = MakeJob("acme", "req-1", "other-kind", 99);
  again.label = "changed";
  JobRecord second;
  bool created = true;
  ASSERT_OK(store_->Create(again, kT0 + 5, &second, &created));
  EXPECT_FALSE(created);
  ExpectSameRecord(second, first);  // nothing changed

  JobRecord other_tenant;
  ASSERT_OK(store_->Create(MakeJob("globex", "req-1"), kT0, &other_tenant, &created));
  EXPECT_TRUE(created);
  EXPECT_NE(other_tenant.id, first.id);

  // An empty request_id is no idempotency key: every create makes a new job.
  const JobRecord a = MustCreate(MakeJob("acme", ""));
  const JobRecord b = MustCreate(MakeJob("acme", ""));
  EXPECT_NE(a.id, b.id);
}

TEST_F(JobStoreTest, ListPaginatesInOrderExactlyOnce) {
  std::vector<std::string> expected;
  for (int i = 0; i < 50; ++i) {
    expected.push_back(MustCreate(MakeJob("acme", "r" + std::to_string(i))).id);
    MustCreate(MakeJob("globex", "r" + std::to_string(i)));  // interleaved noise
  }
  ListFilter f;
  f.tenant = "acme";
  f.page_size = 7;
  std::vector<std::string> seen;
  int pages = 0;
  int64_t last_seq = 0;
  while (true) {
    ListPage page;
    ASSERT_OK(store_->List(f, &page));
    ++pages;
    ASSERT_LE(page.jobs.size(), 7u);
    for (const JobRecord& r : page.jobs) {
      EXPECT_EQ(r.tenant, "acme");
      EXPECT_GT(r.seq, last_seq);
      last_seq = r.seq;
      seen.push_back(r.id);
    }
    if (page.next_after_seq == 0) break;
    EXPECT_EQ(page.next_after_seq, page.jobs.back().seq);
    f.after_seq = page.next_after_seq;
    ASSERT_LT(pages, 20) << "pagination does not terminate";
  }
  EXPECT_EQ(pages, 8);  // 7 * 7 + 1
  EXPECT_EQ(seen, expected);
}

TEST_F(JobStoreTest, ListLastFullPageHasNoNextToken) {
  for (int i = 0; i < 14; ++i) MustCreate(MakeJob("acme"));
  ListFilter f;
  f.tenant = "acme";
  f.page_size = 7;
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  ASSERT_EQ(page.jobs.size(), 7u);
  ASSERT_NE(page.next_after_seq, 0);
  f.after_seq = page.next_after_seq;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 7u);
  EXPECT_EQ(page.next_after_seq, 0);
}

TEST_F(JobStoreTest, ListFiltersByStateAndKind) {
  const JobRecord a1 = MustCreate(MakeJob("acme", "a1", "adjustment"));
  const JobRecord s1 = MustCreate(MakeJob("acme", "s1", "sweep"));
  const JobRecord a2 = MustCreate(MakeJob("acme", "a2", "adjustment"));
  const JobRecord leased = MustLease("w1", kT0 + 1);
  ASSERT_EQ(leased.id, a1.id);

  auto ids = [&](std::optional<JobState> state, const std::string& kind) {
    ListFilter f;
    f.tenant = "acme";
    f.state = state;
    f.kind = kind;
    ListPage page;
    const Status s = store_->List(f, &page);
    EXPECT_TRUE(s.ok()) << s.ToString();
    std::vector<std::string> out;
    for (const JobRecord& r : page.jobs) out.push_back(r.id);
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(ids(std::nullopt, ""), (V{a1.id, s1.id, a2.id}));
  EXPECT_EQ(ids(JobState::kQueued, ""), (V{s1.id, a2.id}));
  EXPECT_EQ(ids(JobState::kRunning, ""), (V{a1.id}));
  EXPECT_EQ(ids(std::nullopt, "adjustment"), (V{a1.id, a2.id}));
  EXPECT_EQ(ids(JobState::kQueued, "adjustment"), (V{a2.id}));
  EXPECT_EQ(ids(JobState::kSucceeded, ""), V{});
  EXPECT_EQ(ids(std::nullopt, "nope"), V{});
}

TEST_F(JobStoreTest, ListValidatesArguments) {
  for (int i = 0; i < 60; ++i) MustCreate(MakeJob("acme"));
  ListFilter f;
  f.tenant = "acme";
  ListPage page;

  f.page_size = 1001;
  Status s = store_->List(f, &page);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("page_size"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("1000"), std::string::npos) << s.message();
  f.page_size = -1;
  EXPECT_EQ(store_->List(f, &page).code(), Status::Code::kInvalidArgument);

  f.page_size = 0;  // default
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 50u);
  EXPECT_NE(page.next_after_seq, 0);

  f.page_size = 1000;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 60u);
  EXPECT_EQ(page.next_after_seq, 0);

  f.tenant = "";
  EXPECT_EQ(store_->List(f, &page).code(), Status::Code::kInvalidArgument);
}

TEST_F(JobStoreTest, LeaseTakesHighestPriorityThenOldest) {
  const JobRecord low_old = MustCreate(MakeJob("acme", "lo1", "adjustment", 0), kT0);
  const JobRecord high_old = MustCreate(MakeJob("acme", "hi1", "adjustment", 5), kT0 + 1);
  const JobRecord low_new = MustCreate(MakeJob("globex", "lo2", "adjustment", 0), kT0 + 2);
  const JobRecord high_new = MustCreate(MakeJob("acme", "hi2", "adjustment", 5), kT0 + 3);
  const JobRecord negative = MustCreate(MakeJob("acme", "neg", "adjustment", -1), kT0 + 4);

  std::vector<std::string> order;
  std::set<std::string> tokens;
  const int64_t now = kT0 + 100;
  for (int i = 0; i < 5; ++i) {
    const JobRecord r = MustLease("w" + std::to_string(i), now);
    order.push_back(r.id);
    EXPECT_EQ(r.state, JobState::kRunning);
    EXPECT_EQ(r.worker_id, "w" + std::to_string(i));
    EXPECT_TRUE(IsLowerHex(r.lease_token, 0, 32)) << r.lease_token;
    tokens.insert(r.lease_token);
    EXPECT_EQ(r.lease_expire_us, now + kLease);
    EXPECT_EQ(r.attempts, 1);
    EXPECT_EQ(r.start_time_us, now);
    EXPECT_EQ(r.stage, 2);
  }
  EXPECT_EQ(order, (std::vector<std::string>{high_old.id, high_new.id, low_old.id, low_new.id,
                                             negative.id}));
  EXPECT_EQ(tokens.size(), 5u);

  std::optional<JobRecord> none;
  ASSERT_OK(store_->LeaseNext("w9", kLease, now, &none));
  EXPECT_FALSE(none.has_value());
}

TEST_F(JobStoreTest, HeartbeatRecordsProgressAndExtendsLease) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord leased = MustLease("w1", kT0 + 10);
  JobProgress p;
  p.fraction = 0.25;
  p.detail = "brick 1.30 m/s O.2";
  p.eta_seconds = 12.5;
  p.step_index = 3;
  p.step_count = 12;
  bool cancel = true;
  const int64_t now = kT0 + 20'000'000;
  ASSERT_OK(store_->Heartbeat(job.id, leased.lease_token, 4, p, kLease, now, &cancel));
  EXPECT_FALSE(cancel);

  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.stage, 4);
  EXPECT_EQ(r.progress.fraction, 0.25);
  EXPECT_EQ(r.progress.detail, p.detail);
  EXPECT_EQ(r.progress.eta_seconds, 12.5);
  EXPECT_EQ(r.progress.step_index, 3);
  EXPECT_EQ(r.progress.step_count, 12);
  EXPECT_EQ(r.lease_expire_us, now + kLease);
  EXPECT_EQ(r.update_time_us, now);

  // Past the original expiry but within the extended one: nothing expires.
  std::vector<std::string> expired;
  ASSERT_OK(store_->ExpireLeases(leased.lease_expire_us + 1, &expired));
  EXPECT_TRUE(expired.empty());
  EXPECT_EQ(MustGet(job.id).state, JobState::kRunning);
}

TEST_F(JobStoreTest, StaleLeaseIsFencedOff) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord first = MustLease("w1", kT0);

  std::vector<std::string> expired;
  ASSERT_OK(store_->ExpireLeases(first.lease_expire_us + 1, &expired));
  EXPECT_EQ(expired, std::vector<std::string>{job.id});
  const JobRecord requeued = MustGet(job.id);
  EXPECT_EQ(requeued.state, JobState::kQueued);
  EXPECT_TRUE(requeued.worker_id.empty());
  EXPECT_TRUE(requeued.lease_token.empty());
  EXPECT_EQ(requeued.lease_expire_us, 0);
  EXPECT_EQ(requeued.attempts, 1);
  EXPECT_EQ(requeued.lost_worker_attempts, 1);
  // The default policy waits before the retry (job_lifecycle_store_test.cc has the rules).
  EXPECT_EQ(requeued.not_before_us, first.lease_expire_us + 1 + RetryBackoffMicros(RetryPolicy{}, 1));

  const int64_t t2 = requeued.not_before_us;
  const JobRecord second = MustLease("w2", t2);
  ASSERT_EQ(second.id, job.id);
  EXPECT_NE(second.lease_token, first.lease_token);
  EXPECT_EQ(second.attempts, 2);
  EXPECT_EQ(second.start_time_us, kT0);  // first lease, not this one
  const JobRecord before = MustGet(job.id);

  // The lost worker wakes up and reports with its old token.
  JobProgress p;
  p.fraction = 0.9;
  bool cancel = false;
  Status s = store_->Heartbeat(job.id, first.lease_token, 5, p, kLease, t2 + 1, &cancel);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(s.message().find("no longer held"), std::string::npos) << s.message();
  EXPECT_EQ(store_->Complete(job.id, first.lease_token, "stale.h5", t2 + 1).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(store_->Fail(job.id, first.lease_token, 7, "late", t2 + 1).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(store_->AcknowledgeCancel(job.id, first.lease_token, t2 + 1).code(),
            Status::Code::kFailedPrecondition);
  ExpectSameRecord(MustGet(job.id), before);

  // The current holder is unaffected.
  ASSERT_OK(store_->Heartbeat(job.id, second.lease_token, 5, p, kLease, t2 + 2, &cancel));
  ASSERT_OK(store_->Complete(job.id, second.lease_token, "j.h5", t2 + 3));
  const JobRecord done = MustGet(job.id);
  EXPECT_EQ(done.state, JobState::kSucceeded);
  EXPECT_EQ(done.result_file, "j.h5");
  EXPECT_EQ(done.progress.fraction, 1.0);
  EXPECT_EQ(done.end_time_us, t2 + 3);
  EXPECT_TRUE(done.lease_token.empty());
  EXPECT_EQ(done.lease_expire_us, 0);

  // A finished job holds no lease at all, not even for the worker that finished it.
  s = store_->Heartbeat(job.id, second.lease_token, 5, p, kLease, t2 + 4, &cancel);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(store_->Complete(job.id, second.lease_token, "again.h5", t2 + 4).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(MustGet(job.id).result_file, "j.h5");

  EXPECT_EQ(
      store_->Heartbeat("j0000000000000000", second.lease_token, 5, p, kLease, t2, &cancel).code(),
      Status::Code::kNotFound);
}

TEST_F(JobStoreTest, FailKeepsAttemptsAndRecordsError) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord leased = MustLease("w1", kT0);
  ASSERT_OK(store_->Fail(job.id, leased.lease_token,
                         static_cast<int>(Status::Code::kInvalidArgument),
                         "belt speed must be positive", kT0 + 5));
  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kFailed);
  EXPECT_EQ(r.error_code, static_cast<int>(Status::Code::kInvalidArgument));
  EXPECT_EQ(r.error_message, "belt speed must be positive");
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.end_time_us, kT0 + 5);
  EXPECT_TRUE(IsTerminal(r.state));
  std::optional<JobRecord> none;
  ASSERT_OK(store_->LeaseNext("w2", kLease, kT0 + 6, &none));
  EXPECT_FALSE(none.has_value());
}

TEST_F(JobStoreTest, CancelQueuedJobIsImmediate) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 7, &r));
  EXPECT_EQ(r.state, JobState::kCancelled);
  EXPECT_EQ(r.end_time_us, kT0 + 7);
  ExpectSameRecord(MustGet(job.id), r);

  std::optional<JobRecord> none;
  ASSERT_OK(store_->LeaseNext("w1", kLease, kT0 + 8, &none));
  EXPECT_FALSE(none.has_value());

  // Cancelling a terminal job is a no-op that still returns the record.
  JobRecord again;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 9, &again));
  ExpectSameRecord(again, r);
}

TEST_F(JobStoreTest, CancelRunningJobGoesThroughTheWorker) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord leased = MustLease("w1", kT0);
  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 1, &r));
  EXPECT_EQ(r.state, JobState::kRunning);
  EXPECT_TRUE(r.cancel_requested);
  EXPECT_EQ(r.lease_token, leased.lease_token);

  bool cancel = false;
  ASSERT_OK(
      store_->Heartbeat(job.id, leased.lease_token, 3, JobProgress{}, kLease, kT0 + 2, &cancel));
  EXPECT_TRUE(cancel);
  ASSERT_OK(store_->AcknowledgeCancel(job.id, leased.lease_token, kT0 + 3));
  const JobRecord done = MustGet(job.id);
  EXPECT_EQ(done.state, JobState::kCancelled);
  EXPECT_EQ(done.end_time_us, kT0 + 3);
  EXPECT_TRUE(done.lease_token.empty());

  EXPECT_EQ(
      store_->Heartbeat(job.id, leased.lease_token, 3, JobProgress{}, kLease, kT0 + 4, &cancel)
          .code(),
      Status::Code::kFailedPrecondition);
  JobRecord again;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 5, &again));
  ExpectSameRecord(again, done);
}

TEST_F(JobStoreTest, ExpiredLeaseIsDeadLetteredAfterMaxLostWorkerAttempts) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  RetryPolicy policy;
  policy.max_lost_worker_attempts = 2;
  policy.backoff_base_us = 0;
  int64_t now = kT0;
  std::vector<JobTransition> expired;

  const JobRecord l1 = MustLease("w1", now);
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, l1.lease_expire_us, &expired));  // not yet: strictly after
  EXPECT_TRUE(expired.empty());
  now = l1.lease_expire_us + 1;
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, now, &expired));
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].id, job.id);
  EXPECT_EQ(expired[0].state, JobState::kQueued);
  EXPECT_EQ(MustGet(job.id).state, JobState::kQueued);
  EXPECT_EQ(MustGet(job.id).lost_worker_attempts, 1);

  const JobRecord l2 = MustLease("w2", now);
  EXPECT_EQ(l2.attempts, 2);
  now = l2.lease_expire_us + 1;
  ASSERT_OK(store_->ReclaimExpiredLeases(policy, now, &expired));
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].state, JobState::kDeadLetter);
  EXPECT_EQ(expired[0].kind, "adjustment");
  EXPECT_EQ(expired[0].start_time_us, kT0);
  EXPECT_EQ(expired[0].end_time_us, now);
  const JobRecord r = MustGet(job.id);
  EXPECT_EQ(r.state, JobState::kDeadLetter);
  EXPECT_TRUE(IsTerminal(r.state));
  EXPECT_EQ(r.lost_worker_attempts, 2);
  EXPECT_EQ(r.failed_run_attempts, 0);
  EXPECT_EQ(r.error_code, static_cast<int>(Status::Code::kUnavailable));
  EXPECT_EQ(r.error_message, "the worker was lost 2 times (its lease expired; max_lost_worker_attempts = 2)");
  EXPECT_EQ(r.end_time_us, now);
  EXPECT_TRUE(r.lease_token.empty());

  ASSERT_OK(store_->ReclaimExpiredLeases(policy, now + kLease * 10, &expired));
  EXPECT_TRUE(expired.empty());
  std::optional<JobRecord> none;
  ASSERT_OK(store_->LeaseNext("w3", kLease, now + kLease * 10, &none));
  EXPECT_FALSE(none.has_value()) << "a dead letter is terminal";
}

TEST_F(JobStoreTest, ExpiredLeaseOfCancelRequestedJobCancels) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord leased = MustLease("w1", kT0);
  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 1, &r));
  std::vector<std::string> expired;
  ASSERT_OK(store_->ExpireLeases(leased.lease_expire_us + 1, &expired));
  EXPECT_EQ(expired, std::vector<std::string>{job.id});
  const JobRecord done = MustGet(job.id);
  EXPECT_EQ(done.state, JobState::kCancelled);
  EXPECT_EQ(done.end_time_us, leased.lease_expire_us + 1);
}

// A worker stuck in I/O that keeps heartbeating after a client's cancel: its heartbeats no
// longer extend the lease, so within one lease (the grace) the job ends CANCELLED.
TEST_F(JobStoreTest, HeartbeatsAfterACancelDoNotExtendTheLease) {
  const JobRecord job = MustCreate(MakeJob("acme", "r"));
  const JobRecord leased = MustLease("w1", kT0);
  JobRecord r;
  ASSERT_OK(store_->RequestCancel("acme", job.id, kT0 + 1, &r));
  bool cancel = false;
  for (int64_t t = kT0 + 2; t < leased.lease_expire_us; t += kLease / 4) {
    ASSERT_OK(store_->Heartbeat(job.id, leased.lease_token, 3, JobProgress{}, kLease, t, &cancel));
    EXPECT_TRUE(cancel);
  }
  EXPECT_EQ(MustGet(job.id).lease_expire_us, leased.lease_expire_us);
  std::vector<std::string> expired;
  ASSERT_OK(store_->ExpireLeases(leased.lease_expire_us + 1, &expired));
  EXPECT_EQ(expired, std::vector<std::string>{job.id});
  EXPECT_EQ(MustGet(job.id).state, JobState::kCancelled);
}

TEST_F(JobStoreTest, EverythingSurvivesReopen) {
  std::vector<JobRecord> jobs;
  for (int i = 0; i < 5; ++i) jobs.push_back(MustCreate(MakeJob("acme", "r" + std::to_string(i))));
  const JobRecord leased = MustLease("w1", kT0 + 1);
  JobProgress p;
  p.fraction = 0.5;
  p.detail = "halfway";
  bool cancel = false;
  ASSERT_OK(store_->Heartbeat(leased.id, leased.lease_token, 4, p, kLease, kT0 + 2, &cancel));
  std::vector<JobRecord> before;
  for (const JobRecord& j : jobs) before.push_back(MustGet(j.id));

  Reopen();
  ASSERT_NE(store_, nullptr);
  for (const JobRecord& b : before) ExpectSameRecord(MustGet(b.id), b);
  // The reopened store carries on: the lease is still valid, ids and seqs keep growing.
  ASSERT_OK(store_->Complete(leased.id, leased.lease_token, "out.h5", kT0 + 3));
  const JobRecord later = MustCreate(MakeJob("acme", "after-reopen"));
  EXPECT_GT(later.seq, before.back().seq);
  JobRecord dup;
  bool created = true;
  ASSERT_OK(store_->Create(MakeJob("acme", "r0"), kT0, &dup, &created));
  EXPECT_FALSE(created);
  EXPECT_EQ(dup.id, jobs[0].id);
}

// Reads the migration bookkeeping straight from the file, bypassing the store.
void ReadMigrations(const std::string& path, int* count, int* max_version, std::string* journal) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*), MAX(version) FROM schema_migrations", -1, &st,
                               nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  *count = sqlite3_column_int(st, 0);
  *max_version = sqlite3_column_int(st, 1);
  sqlite3_finalize(st);
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  *journal = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(JobStoreTest, ReopenDoesNotRerunMigrations) {
  MustCreate(MakeJob("acme", "r"));
  Reopen();
  Reopen();
  store_.reset();
  int count = 0, version = 0;
  std::string journal;
  ReadMigrations(db_path(), &count, &version, &journal);
  EXPECT_EQ(count, 4);  // 1: jobs, 2: sweeps, 3: the job lifecycle, 4: retention
  EXPECT_EQ(version, 4);
  EXPECT_EQ(journal, "wal");
}

TEST_F(JobStoreTest, RefusesSchemaFromTheFuture) {
  store_.reset();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "INSERT INTO schema_migrations VALUES (99, 0)", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  std::unique_ptr<JobStore> s;
  const Status st = OpenSqliteJobStore(db_path(), &s);
  EXPECT_EQ(st.code(), Status::Code::kFailedPrecondition) << st.ToString();
  EXPECT_EQ(s, nullptr);
}

TEST(JobStoreOpenTest, GarbageFileIsCorruption) {
  TempDir dir;
  const std::string path = dir.File("garbage.db");
  {
    std::ofstream f(path, std::ios::binary);
    for (int i = 0; i < 512; ++i) f << "this is not a database ";
  }
  std::unique_ptr<JobStore> s;
  const Status st = OpenSqliteJobStore(path, &s);
  EXPECT_EQ(st.code(), Status::Code::kCorruption) << st.ToString();
}

TEST(JobStoreOpenTest, UnwritableLocationIsIoError) {
  TempDir dir;
  std::unique_ptr<JobStore> s;
  const Status st = OpenSqliteJobStore(dir.File("missing-dir/jobs.db"), &s);
  EXPECT_EQ(st.code(), Status::Code::kIoError) << st.ToString();
}

TEST(JobStoreOpenTest, InMemoryStoreWorks) {
  std::unique_ptr<JobStore> s;
  ASSERT_OK(OpenSqliteJobStore(":memory:", &s));
  JobRecord r;
  bool created = false;
  ASSERT_OK(s->Create(MakeJob("acme", "x"), kT0, &r, &created));
  EXPECT_TRUE(created);
}

// Ids and lease tokens come from getrandom(2) (RandomHex in job_lifecycle.cc) and keep
// the formats they had with the seeded PRNG: "j" + 16 and 32 lowercase hex digits. Every
// digit showing up at every position catches an encoder that loses a nibble; with 10,000
// uniform draws a digit is missing from a position with probability ~16 * (15/16)^10000.
TEST(JobStoreOpenTest, TenThousandIdsAndLeaseTokensAreUniqueAndKeepTheirFormat) {
  constexpr int kJobs = 10'000;
  std::unique_ptr<JobStore> s;
  ASSERT_OK(OpenSqliteJobStore(":memory:", &s));
  std::set<std::string> ids, tokens;
  std::vector<std::set<char>> digits_at(16);
  for (int i = 0; i < kJobs; ++i) {
    JobRecord r;
    bool created = false;
    ASSERT_OK(s->Create(MakeJob("acme"), kT0, &r, &created));
    ASSERT_TRUE(r.id.starts_with("j") && IsLowerHex(r.id, 1, 16)) << r.id;
    ids.insert(r.id);
    for (size_t p = 0; p < 16; ++p) digits_at[p].insert(r.id[1 + p]);
  }
  EXPECT_EQ(ids.size(), static_cast<size_t>(kJobs));
  for (size_t p = 0; p < 16; ++p) EXPECT_EQ(digits_at[p].size(), 16u) << "position " << p;
  for (int i = 0; i < kJobs; ++i) {
    std::optional<JobRecord> leased;
    ASSERT_OK(s->LeaseNext("w", kLease, kT0, &leased));
    ASSERT_TRUE(leased.has_value());
    ASSERT_TRUE(IsLowerHex(leased->lease_token, 0, 32)) << leased->lease_token;
    tokens.insert(leased->lease_token);
  }
  EXPECT_EQ(tokens.size(), static_cast<size_t>(kJobs));
}

TEST_F(JobStoreTest, ConcurrentCreatesAllSucceedWithDistinctIds) {
  constexpr int kThreads = 4, kPerThread = 200;
  std::vector<std::vector<std::string>> ids(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        JobRecord r;
        bool created = false;
        const Status s = store_->Create(
            MakeJob("acme", "t" + std::to_string(t) + "-" + std::to_string(i)), kT0, &r, &created);
        if (!s.ok() || !created) {
          ADD_FAILURE() << s.ToString();
          return;
        }
        ids[t].push_back(r.id);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  std::set<std::string> all;
  for (const auto& v : ids) {
    EXPECT_EQ(v.size(), static_cast<size_t>(kPerThread));
    all.insert(v.begin(), v.end());
  }
  EXPECT_EQ(all.size(), static_cast<size_t>(kThreads * kPerThread));

  ListFilter f;
  f.tenant = "acme";
  f.page_size = 1000;
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), all.size());
}

TEST_F(JobStoreTest, ConcurrentWorkersLeaseEachJobOnce) {
  constexpr int kJobs = 100, kWorkers = 4;
  for (int i = 0; i < kJobs; ++i) MustCreate(MakeJob("acme", std::to_string(i)));
  std::mutex mu;
  std::vector<std::string> leased;
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w) {
    threads.emplace_back([&, w] {
      while (true) {
        std::optional<JobRecord> r;
        const Status s = store_->LeaseNext("w" + std::to_string(w), kLease, kT0, &r);
        if (!s.ok()) {
          ADD_FAILURE() << s.ToString();
          return;
        }
        if (!r) return;
        const Status c = store_->Complete(r->id, r->lease_token, r->id + ".h5", kT0 + 1);
        if (!c.ok()) ADD_FAILURE() << c.ToString();
        std::lock_guard lock(mu);
        leased.push_back(r->id);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(leased.size(), static_cast<size_t>(kJobs));
  EXPECT_EQ(std::set<std::string>(leased.begin(), leased.end()).size(), static_cast<size_t>(kJobs));
}

// Two stores on one file stand in for two processes: they only coordinate through SQLite's
// file locks, which BEGIN IMMEDIATE plus the busy timeout must make invisible.
TEST_F(JobStoreTest, TwoConnectionsOnOneFileDoNotFailWithBusy) {
  std::unique_ptr<JobStore> other;
  ASSERT_OK(OpenSqliteJobStore(db_path(), &other));
  constexpr int kPerStore = 150;
  auto run = [&](JobStore* s, const std::string& prefix) {
    for (int i = 0; i < kPerStore; ++i) {
      JobRecord r;
      bool created = false;
      const Status st = s->Create(MakeJob("acme", prefix + std::to_string(i)), kT0, &r, &created);
      if (!st.ok()) {
        ADD_FAILURE() << st.ToString();
        return;
      }
      std::optional<JobRecord> l;
      const Status ls = s->LeaseNext(prefix, kLease, kT0, &l);
      if (!ls.ok()) ADD_FAILURE() << ls.ToString();
    }
  };
  std::thread a(run, store_.get(), "a");
  std::thread b(run, other.get(), "b");
  a.join();
  b.join();
  ListFilter f;
  f.tenant = "acme";
  f.page_size = 1000;
  f.state = JobState::kRunning;
  ListPage page;
  ASSERT_OK(store_->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 2u * kPerStore);
}

}  // namespace
}  // namespace sorter::storage
