// The store's group commit (storage/sqlite_job_repository.cc, InTransaction): concurrent creates share
// one transaction and one fsync. What must hold is that a batch behaves exactly like the
// same creates one after another: each acknowledged job is stored once, a repeated
// request_id inside or across batches returns the first job, a create refused inside a
// batch takes no other create with it, and everything acknowledged is in the file.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "storage/job_store.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using test_util::TempDir;

constexpr int64_t kT0 = 1'700'000'000'000'000;

NewJob MakeJob(const std::string& tenant, const std::string& request_id) {
  NewJob j;
  j.tenant = tenant;
  j.request_id = request_id;
  j.kind = "adjustment";
  j.spec = "spec";
  return j;
}

std::vector<JobRecord> ListAll(JobStore* store, const std::string& tenant) {
  std::vector<JobRecord> all;
  ListFilter f;
  f.tenant = tenant;
  f.page_size = 1000;
  for (;;) {
    ListPage page;
    const Status s = store->List(f, &page);
    EXPECT_TRUE(s.ok()) << s.ToString();
    all.insert(all.end(), page.jobs.begin(), page.jobs.end());
    if (!s.ok() || page.next_after_seq == 0) break;
    f.after_seq = page.next_after_seq;
  }
  return all;
}

// 16 threads in pairs: both threads of a pair send the same 40 request ids, so every id
// races with its twin, inside one batch or across two.
TEST(GroupCommit, RacingRepeatsOfARequestIdGetOneJobAndEveryJobIsInTheFile) {
  TempDir dir;
  std::unique_ptr<JobStore> store;
  ASSERT_TRUE(OpenSqliteJobStore(dir.File("jobs.db"), &store).ok());
  constexpr int kThreads = 16, kPerThread = 40;
  std::mutex mu;
  std::map<std::string, std::set<std::string>> ids_by_request;  // request id -> job ids answered
  std::atomic<int> created_count{0}, errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        const std::string request = "pair" + std::to_string(t / 2) + "-" + std::to_string(i);
        JobRecord r;
        bool created = false;
        const Status s = store->Create(MakeJob("acme", request), kT0 + i, &r, &created);
        if (!s.ok() || r.request_id != request) {
          ++errors;
          continue;
        }
        if (created) ++created_count;
        std::lock_guard lock(mu);
        ids_by_request[request].insert(r.id);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(errors.load(), 0);
  constexpr int kUnique = kThreads / 2 * kPerThread;
  EXPECT_EQ(created_count.load(), kUnique);
  ASSERT_EQ(ids_by_request.size(), static_cast<size_t>(kUnique));
  for (const auto& [request, ids] : ids_by_request) EXPECT_EQ(ids.size(), 1u) << request;

  // Reopen the file: every acknowledged job is there, once.
  store.reset();
  ASSERT_TRUE(OpenSqliteJobStore(dir.File("jobs.db"), &store).ok());
  const std::vector<JobRecord> all = ListAll(store.get(), "acme");
  EXPECT_EQ(all.size(), static_cast<size_t>(kUnique));
  std::set<std::string> stored;
  for (const JobRecord& r : all) stored.insert(r.id);
  for (const auto& [request, ids] : ids_by_request) EXPECT_TRUE(stored.count(*ids.begin())) << request;
}

// One tenant at its queued quota and one without a quota share the batches: the refused
// creates roll back only themselves.
TEST(GroupCommit, ARefusedCreateInABatchTakesNoOtherCreateWithIt) {
  TempDir dir;
  std::unique_ptr<JobStore> store;
  ASSERT_TRUE(OpenSqliteJobStore(dir.File("jobs.db"), &store).ok());
  constexpr int kThreads = 12, kPerThread = 20, kLimit = 7;
  std::atomic<int> limited_ok{0}, limited_refused{0}, free_ok{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        const bool limited = (t + i) % 2 == 0;
        NewJob j = MakeJob(limited ? "limited" : "free", "t" + std::to_string(t) + "-" + std::to_string(i));
        if (limited) j.max_queued_jobs = kLimit;
        JobRecord r;
        bool created = false;
        const Status s = store->Create(j, kT0, &r, &created);
        if (s.ok() && created) {
          ++(limited ? limited_ok : free_ok);
        } else if (limited && s.code() == Status::Code::kResourceExhausted) {
          ++limited_refused;
        } else {
          ++other;
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(limited_ok.load(), kLimit);
  EXPECT_EQ(limited_ok.load() + limited_refused.load(), kThreads * kPerThread / 2);
  EXPECT_EQ(free_ok.load(), kThreads * kPerThread / 2);
  EXPECT_EQ(ListAll(store.get(), "limited").size(), static_cast<size_t>(kLimit));
  EXPECT_EQ(ListAll(store.get(), "free").size(), static_cast<size_t>(kThreads * kPerThread / 2));
}

}  // namespace
}  // namespace sorter::storage
