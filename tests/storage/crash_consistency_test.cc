// Crash consistency of the SQLite job store under simulated power cuts
// (tests/storage/power_cut_vfs.h: writes not yet synced are lost). What must hold after
// every cut: each call the store acknowledged (returned OK) is in the file with its state,
// a call cut off mid-way either happened or did not (nothing in between), and
// PRAGMA integrity_check is "ok". The negative control opens the store without fsync and
// shows that the same check then finds acknowledged jobs missing: the VFS can tell.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "storage/job_store.h"
#include "tests/storage/power_cut_vfs.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using test_util::PowerCutVfs;
using test_util::TempDir;

constexpr int64_t kT0 = 1'700'000'000'000'000;
constexpr int64_t kLongLease = 3'600'000'000;  // no lease lapses during a test
constexpr char kTenant[] = "acme";

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

NewJob MakeJob(const std::string& request_id) {
  NewJob j;
  j.tenant = kTenant;
  j.request_id = request_id;
  j.kind = "adjustment";
  j.spec = "spec of " + request_id;
  return j;
}

Status OpenThrough(const PowerCutVfs& vfs, const std::string& path, bool unsafe_no_fsync,
                   std::unique_ptr<JobStore>* out) {
  SqliteStoreOptions options;
  options.vfs_name = vfs.name();
  options.unsafe_no_fsync = unsafe_no_fsync;
  return OpenSqliteJobStore(path, options, out);
}

// PRAGMA integrity_check through the VFS, its rows joined ("ok" when sound).
std::string IntegrityCheck(const PowerCutVfs& vfs, const std::string& path) {
  sqlite3* db = nullptr;
  std::string result;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, vfs.name().c_str()) != SQLITE_OK) {
    result = std::string("open: ") + sqlite3_errmsg(db);
  } else {
    sqlite3_busy_timeout(db, 5000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) != SQLITE_OK) {
      result = std::string("prepare: ") + sqlite3_errmsg(db);
    } else {
      int rc;
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (!result.empty()) result += "; ";
        result += reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      }
      if (rc != SQLITE_DONE) result += std::string(" step: ") + sqlite3_errmsg(db);
      sqlite3_finalize(st);
    }
  }
  sqlite3_close_v2(db);
  return result;
}

std::map<std::string, JobRecord> AllJobs(JobStore* store) {
  std::map<std::string, JobRecord> all;
  ListFilter f;
  f.tenant = kTenant;
  f.page_size = 1000;
  for (;;) {
    ListPage page;
    const Status s = store->List(f, &page);
    EXPECT_TRUE(s.ok()) << s.ToString();
    for (JobRecord& r : page.jobs) all.emplace(r.id, std::move(r));
    if (!s.ok() || page.next_after_seq == 0) break;
    f.after_seq = page.next_after_seq;
  }
  return all;
}

// What the test knows about the file: the states each job may be in after a cut (one
// state when its last call was acknowledged, before-or-after when a call on it was cut off),
// and the calls cut off whose job the test cannot name.
struct Model {
  std::map<std::string, std::set<JobState>> jobs;
  std::map<std::string, std::string> lease_tokens;  // RUNNING jobs leased by the test
  int unacknowledged_creates = 0;  // each job of these may or may not be in the file
  int unacknowledged_leases = 0;   // each may have moved one QUEUED job to RUNNING

  void Acknowledge(const std::string& id, JobState state) { jobs[id] = {state}; }
  void CutOff(const std::string& id, JobState before, JobState after) { jobs[id] = {before, after}; }
  size_t acknowledged_count() const { return jobs.size(); }
};

// Checks the reopened store against the model and then makes the model what the file
// says (every call so far is now settled). Returns the acknowledged jobs missing.
int CheckAgainstModel(JobStore* store, Model* model) {
  const std::map<std::string, JobRecord> found = AllJobs(store);
  int missing = 0, leased_by_cut_off_lease = 0, unknown = 0;
  for (const auto& [id, states] : model->jobs) {
    const auto it = found.find(id);
    if (it == found.end()) {
      ++missing;
      ADD_FAILURE() << "acknowledged job " << id << " is not in the file";
      continue;
    }
    const JobState state = it->second.state;
    if (states.count(state) != 0) continue;
    if (states == std::set<JobState>{JobState::kQueued} && state == JobState::kRunning) {
      // A sweep parent is started by the lease of its child, in the same transaction.
      if (it->second.child_count > 0 && model->unacknowledged_leases > 0) continue;
      ++leased_by_cut_off_lease;
      continue;
    }
    std::string expected;
    for (JobState e : states) expected += (expected.empty() ? "" : " or ") + std::string(JobStateName(e));
    ADD_FAILURE() << "job " << id << " is " << JobStateName(state) << ", expected " << expected;
  }
  for (const auto& [id, record] : found) {
    if (model->jobs.count(id) != 0) continue;
    ++unknown;
    if (record.state == JobState::kRunning) {
      ++leased_by_cut_off_lease;
    } else {
      EXPECT_EQ(record.state, JobState::kQueued) << "job " << id << " that no call acknowledged";
    }
  }
  EXPECT_LE(unknown, model->unacknowledged_creates) << "jobs in the file that no create acknowledged";
  EXPECT_LE(leased_by_cut_off_lease, model->unacknowledged_leases) << "RUNNING jobs no lease acknowledged";

  Model settled;
  for (const auto& [id, record] : found) {
    settled.Acknowledge(id, record.state);
    if (record.state == JobState::kRunning) settled.lease_tokens[id] = record.lease_token;
  }
  *model = std::move(settled);
  return missing;
}

// After a cut: the store's connection closes while the power is off (its last writes
// fail, as they would on a machine that is gone), then the machine boots again and the
// store reopens through the VFS, which rebuilds the WAL index from the surviving WAL.
void Reboot(PowerCutVfs* vfs, const std::string& path, std::unique_ptr<JobStore>* store) {
  if (!vfs->power_is_off()) vfs->CutPower();
  store->reset();
  vfs->RestorePower();
  const Status s = OpenThrough(*vfs, path, /*unsafe_no_fsync=*/false, store);
  ASSERT_TRUE(s.ok()) << "reopen after the power cut: " << s.ToString();
}

// --- a power cut right after each acknowledged call --------------------------------------

TEST(CrashConsistency, EveryAcknowledgedCallSurvivesAPowerCutRightAfterIt) {
  PowerCutVfs vfs("power_cut");
  TempDir dir;
  const std::string path = dir.File("jobs.db");
  std::unique_ptr<JobStore> store;
  ASSERT_OK(OpenThrough(vfs, path, false, &store));
  Model model;
  constexpr int kRounds = 60;
  int64_t now = kT0;
  for (int round = 0; round < kRounds; ++round) {
    // The call of this round: mostly creates, and leases and completes of earlier jobs.
    if (round % 3 == 1) {
      std::optional<JobRecord> leased;
      ASSERT_OK(store->LeaseNext("w", kLongLease, ++now, &leased));
      ASSERT_TRUE(leased.has_value());
      model.Acknowledge(leased->id, JobState::kRunning);
      model.lease_tokens[leased->id] = leased->lease_token;
    } else if (round % 3 == 2 && !model.lease_tokens.empty()) {
      const auto [id, token] = *model.lease_tokens.begin();
      ASSERT_OK(store->Complete(id, token, id + "-a1.h5", ++now));
      model.Acknowledge(id, JobState::kSucceeded);
      model.lease_tokens.erase(id);
    } else {
      JobRecord r;
      bool created = false;
      ASSERT_OK(store->Create(MakeJob("r" + std::to_string(round)), ++now, &r, &created));
      ASSERT_TRUE(created);
      model.Acknowledge(r.id, JobState::kQueued);
    }
    // Drop everything unsynced, or let some (half) or all of it reach the disk.
    const double keep = ((round / 3) % 3) * 0.5;
    vfs.CutPower(keep, /*seed=*/static_cast<uint64_t>(round));
    const size_t acknowledged = model.acknowledged_count();
    ASSERT_NO_FATAL_FAILURE(Reboot(&vfs, path, &store));
    EXPECT_EQ(CheckAgainstModel(store.get(), &model), 0) << "round " << round;
    EXPECT_EQ(model.acknowledged_count(), acknowledged) << "round " << round;
    ASSERT_EQ(IntegrityCheck(vfs, path), "ok") << "round " << round;
  }
  std::printf("%d power cuts, %zu acknowledged jobs all present, %lld syncs, %lld unsynced blocks dropped\n",
              kRounds, model.acknowledged_count(), static_cast<long long>(vfs.sync_count()),
              static_cast<long long>(vfs.dropped_block_count()));
}

// --- a power cut inside every write and sync of a fixed workload -------------------------

// One run of the workload: single-threaded, so the n-th write/sync/truncate is the same
// call in every run. It stops at the first failed call, which must be the cut.
class Workload {
 public:
  Workload(PowerCutVfs* vfs, const std::string& path, JobStore* store, Model* model)
      : vfs_(vfs), path_(path), store_(store), model_(model) {}
  ~Workload() {
    if (checkpointer_ != nullptr) sqlite3_close_v2(checkpointer_);
  }

  // Every kind of call that changes a job, and WAL checkpoints into the database file from
  // a second connection (the store's own come only every 1000 pages).
  void Run() {
    for (const char* r : {"a", "b", "c", "d"}) {
      if (!Create(r)) return;
    }
    // a, b and c are leased in creation order; b's retry waits for its backoff, so the
    // sweep's children are next.
    std::string a, b, c, e;
    if (!Lease(&a) || !Heartbeat(a) || !Checkpoint() || !Complete(a)) return;
    if (!Lease(&b) || !FailTransient(b)) return;
    if (!Lease(&c) || !CancelQueued("d")) return;
    if (!CreateSweep("sweep", 3) || !Checkpoint()) return;
    if (!Fail(c) || !Lease(&e) || !Complete(e)) return;
    for (const char* r : {"f", "g", "h"}) {
      if (!Create(r)) return;
    }
    if (!Checkpoint()) return;
    std::string f;
    if (!Lease(&f) || !Complete(f)) return;
  }

 private:
  // A call failed: only the power cut may make one fail.
  bool CutOff(const Status& s, const char* what) {
    EXPECT_TRUE(vfs_->power_is_off()) << what << " failed with the power on: " << s.ToString();
    return false;
  }

  bool Create(const std::string& request_id) {
    JobRecord r;
    bool created = false;
    const Status s = store_->Create(MakeJob(request_id), ++now_, &r, &created);
    if (!s.ok()) {
      ++model_->unacknowledged_creates;
      return CutOff(s, "Create");
    }
    model_->Acknowledge(r.id, JobState::kQueued);
    return true;
  }

  bool CreateSweep(const std::string& request_id, int children) {
    JobRecord r;
    bool created = false;
    const Status s =
        store_->CreateWithChildren(MakeJob(request_id), std::vector<NewJob>(children, MakeJob("")), ++now_, &r, &created);
    if (!s.ok()) {
      model_->unacknowledged_creates += 1 + children;
      return CutOff(s, "CreateWithChildren");
    }
    model_->Acknowledge(r.id, JobState::kQueued);
    std::vector<JobRecord> kids;
    if (const Status ls = store_->ListChildren(r.id, &kids); !ls.ok()) return CutOff(ls, "ListChildren");
    for (const JobRecord& k : kids) model_->Acknowledge(k.id, JobState::kQueued);
    return true;
  }

  bool Lease(std::string* id) {
    std::optional<JobRecord> leased;
    const Status s = store_->LeaseNext("w", kLongLease, ++now_, &leased);
    if (!s.ok()) {
      ++model_->unacknowledged_leases;
      return CutOff(s, "LeaseNext");
    }
    EXPECT_TRUE(leased.has_value());
    if (!leased.has_value()) return false;
    *id = leased->id;
    model_->Acknowledge(*id, JobState::kRunning);
    // The first lease of a child starts its parent, in the same transaction.
    if (!leased->parent_id.empty()) model_->Acknowledge(leased->parent_id, JobState::kRunning);
    tokens_[*id] = leased->lease_token;
    return true;
  }

  bool Heartbeat(const std::string& id) {
    bool cancel = false;
    const Status s = store_->Heartbeat(id, tokens_[id], 3, JobProgress{0.5, "half", 1.0, 1, 2}, kLongLease,
                                       ++now_, &cancel);
    return s.ok() || CutOff(s, "Heartbeat");
  }

  bool Complete(const std::string& id) {
    return Transition(store_->Complete(id, tokens_[id], id + "-a1.h5", ++now_), "Complete", id, JobState::kRunning,
                      JobState::kSucceeded);
  }
  bool FailTransient(const std::string& id) {
    JobState state = JobState::kQueued;
    return Transition(store_->FailTransient(id, tokens_[id], 13, "transient", RetryPolicy{}, ++now_, &state),
                      "FailTransient", id, JobState::kRunning, JobState::kQueued);
  }
  bool Fail(const std::string& id) {
    return Transition(store_->Fail(id, tokens_[id], 3, "permanent", ++now_), "Fail", id, JobState::kRunning,
                      JobState::kFailed);
  }
  bool CancelQueued(const std::string& request_id) {
    JobRecord r;
    bool found = false;
    if (const Status s = store_->GetByRequestId(kTenant, request_id, &r, &found); !s.ok() || !found) {
      ADD_FAILURE() << "job " << request_id << ": " << s.ToString();
      return false;
    }
    JobRecord out;
    return Transition(store_->RequestCancel(kTenant, r.id, ++now_, &out), "RequestCancel", r.id, JobState::kQueued,
                      JobState::kCancelled);
  }

  bool Transition(const Status& s, const char* what, const std::string& id, JobState before, JobState after) {
    if (!s.ok()) {
      model_->CutOff(id, before, after);
      return CutOff(s, what);
    }
    model_->Acknowledge(id, after);
    return true;
  }

  bool Checkpoint() {
    if (checkpointer_ == nullptr) {
      if (sqlite3_open_v2(path_.c_str(), &checkpointer_, SQLITE_OPEN_READWRITE, vfs_->name().c_str()) != SQLITE_OK) {
        return CutOff(Status::IoError(sqlite3_errmsg(checkpointer_)), "open the checkpointer");
      }
      sqlite3_busy_timeout(checkpointer_, 5000);
    }
    // TRUNCATE: copies the WAL into the database, syncs it, and empties the WAL, so the
    // next commits write the WAL from its start again.
    if (sqlite3_exec(checkpointer_, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr) != SQLITE_OK) {
      return CutOff(Status::IoError(sqlite3_errmsg(checkpointer_)), "wal_checkpoint");
    }
    return true;
  }

  PowerCutVfs* vfs_;
  std::string path_;
  JobStore* store_;
  Model* model_;
  sqlite3* checkpointer_ = nullptr;
  std::map<std::string, std::string> tokens_;
  int64_t now_ = kT0;
};

TEST(CrashConsistency, PowerCutInsideEveryWriteAndSyncOfAWorkload) {
  PowerCutVfs vfs("power_cut");
  // A run without a cut counts the workload's writes, syncs and truncations, the open of
  // the new store (its migrations) included.
  int64_t calls = 0;
  {
    TempDir dir;
    const int64_t before = vfs.mutating_call_count();
    std::unique_ptr<JobStore> store;
    ASSERT_OK(OpenThrough(vfs, dir.File("jobs.db"), false, &store));
    Model model;
    Workload(&vfs, dir.File("jobs.db"), store.get(), &model).Run();
    calls = vfs.mutating_call_count() - before;
    ASSERT_EQ(model.acknowledged_count(), 11u);  // 7 creates and a sweep of 1 + 3
  }
  ASSERT_GT(calls, 20);
  int cut_in_open = 0;
  size_t acknowledged_total = 0;
  for (int64_t n = 1; n <= calls; ++n) {
    SCOPED_TRACE("power cut in call " + std::to_string(n) + " of " + std::to_string(calls));
    TempDir dir;
    const std::string path = dir.File("jobs.db");
    // Even cuts drop all unsynced data; odd ones keep each block with probability 1/2.
    vfs.CutPowerAfter(n, n % 2 == 0 ? 0.0 : 0.5, static_cast<uint64_t>(n));
    std::unique_ptr<JobStore> store;
    Model model;
    if (const Status s = OpenThrough(vfs, path, false, &store); !s.ok()) {
      ASSERT_TRUE(vfs.power_is_off()) << s.ToString();
      ++cut_in_open;
    } else {
      Workload(&vfs, path, store.get(), &model).Run();
      ASSERT_TRUE(vfs.power_is_off()) << "the workload ran to its end without reaching the cut";
    }
    acknowledged_total += model.acknowledged_count();
    ASSERT_NO_FATAL_FAILURE(Reboot(&vfs, path, &store));
    EXPECT_EQ(CheckAgainstModel(store.get(), &model), 0);
    ASSERT_EQ(IntegrityCheck(vfs, path), "ok");
    // The recovered store works: a new job goes in and can be leased.
    JobRecord r;
    bool created = false;
    ASSERT_OK(store->Create(MakeJob("after the cut"), kT0, &r, &created));
    EXPECT_TRUE(created);
  }
  std::printf("%lld power cuts (%d of them while opening the new store), %zu acknowledged jobs checked, "
              "%lld unsynced blocks dropped, %lld kept\n",
              static_cast<long long>(calls), cut_in_open, acknowledged_total,
              static_cast<long long>(vfs.dropped_block_count()), static_cast<long long>(vfs.kept_block_count()));
}

// --- a power cut while several threads create, lease and complete ------------------------

// The interleaving differs from run to run; the cut comes inside the n-th write or sync,
// whichever call that is, and the check holds for every interleaving. Rounds go on in the
// same file, so later rounds start from a recovered one.
TEST(CrashConsistency, PowerCutDuringConcurrentCreatesLeasesAndCompletes) {
  PowerCutVfs vfs("power_cut");
  TempDir dir;
  const std::string path = dir.File("jobs.db");
  std::unique_ptr<JobStore> store;
  ASSERT_OK(OpenThrough(vfs, path, false, &store));
  constexpr int kRounds = 6, kCreators = 3, kWorkers = 2, kMaxCreatesPerThread = 3000;
  std::mt19937_64 rng(20261214);
  Model model;
  std::atomic<int64_t> clock{kT0};
  int64_t acknowledged_creates = 0, acknowledged_completes = 0;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const int64_t cut_after = std::uniform_int_distribution<int64_t>(50, 2000)(rng);
    vfs.CutPowerAfter(cut_after, round % 2 == 0 ? 0.0 : 0.5, static_cast<uint64_t>(round));
    std::mutex mu;  // guards model
    // Acknowledgements of one job can reach the model out of order (a worker's lease before
    // the creator's create), so a job's state only moves forward here.
    auto acknowledge = [&](const std::string& id, JobState state) {
      std::set<JobState>& states = model.jobs[id];
      if (states.empty() || static_cast<int>(*states.rbegin()) < static_cast<int>(state)) states = {state};
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < kCreators; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < kMaxCreatesPerThread; ++i) {
          JobRecord r;
          bool created = false;
          const std::string request = "r" + std::to_string(round) + "-" + std::to_string(t) + "-" + std::to_string(i);
          const Status s = store->Create(MakeJob(request), ++clock, &r, &created);
          std::lock_guard lock(mu);
          if (!s.ok()) {
            EXPECT_TRUE(vfs.power_is_off()) << s.ToString();
            ++model.unacknowledged_creates;
            return;
          }
          acknowledge(r.id, JobState::kQueued);
          ++acknowledged_creates;
        }
      });
    }
    for (int w = 0; w < kWorkers; ++w) {
      threads.emplace_back([&, w] {
        const std::string worker = "w" + std::to_string(w);
        while (!vfs.power_is_off()) {
          std::optional<JobRecord> leased;
          Status s = store->LeaseNext(worker, kLongLease, ++clock, &leased);
          if (!s.ok()) {
            std::lock_guard lock(mu);
            EXPECT_TRUE(vfs.power_is_off()) << s.ToString();
            ++model.unacknowledged_leases;
            return;
          }
          if (!leased.has_value()) {
            std::this_thread::yield();
            continue;
          }
          {
            std::lock_guard lock(mu);
            acknowledge(leased->id, JobState::kRunning);
          }
          s = store->Complete(leased->id, leased->lease_token, leased->id + "-a1.h5", ++clock);
          std::lock_guard lock(mu);
          if (!s.ok()) {
            EXPECT_TRUE(vfs.power_is_off()) << s.ToString();
            model.CutOff(leased->id, JobState::kRunning, JobState::kSucceeded);
            return;
          }
          acknowledge(leased->id, JobState::kSucceeded);
          ++acknowledged_completes;
        }
      });
    }
    for (std::thread& th : threads) th.join();
    EXPECT_TRUE(vfs.power_is_off()) << "the creates ran out before the cut after " << cut_after << " calls";
    ASSERT_NO_FATAL_FAILURE(Reboot(&vfs, path, &store));
    EXPECT_EQ(CheckAgainstModel(store.get(), &model), 0);
    ASSERT_EQ(IntegrityCheck(vfs, path), "ok");
  }
  std::printf("%d power cuts, %lld creates and %lld completes acknowledged, %zu jobs in the file\n", kRounds,
              static_cast<long long>(acknowledged_creates), static_cast<long long>(acknowledged_completes),
              model.acknowledged_count());
}

// --- the negative control ----------------------------------------------------------------

// Creates `jobs` jobs, cutting the power (dropping everything unsynced) after each
// acknowledged create and rebooting; returns how many acknowledged jobs are missing at the
// end. *integrity: the last PRAGMA integrity_check.
int AcknowledgedJobsLostToPowerCuts(bool unsafe_no_fsync, int jobs, std::string* integrity) {
  PowerCutVfs vfs("power_cut");
  TempDir dir;
  const std::string path = dir.File("jobs.db");
  std::set<std::string> acknowledged;
  std::unique_ptr<JobStore> store;
  for (int i = 0; i < jobs; ++i) {
    const Status s = OpenThrough(vfs, path, unsafe_no_fsync, &store);
    EXPECT_TRUE(s.ok()) << s.ToString();
    if (!s.ok()) return -1;
    JobRecord r;
    bool created = false;
    const Status cs = store->Create(MakeJob("r" + std::to_string(i)), kT0 + i, &r, &created);
    EXPECT_TRUE(cs.ok()) << cs.ToString();
    if (cs.ok()) acknowledged.insert(r.id);
    vfs.CutPower();
    store.reset();
    vfs.RestorePower();
  }
  EXPECT_TRUE(OpenThrough(vfs, path, unsafe_no_fsync, &store).ok());
  if (store == nullptr) return -1;
  const std::map<std::string, JobRecord> found = AllJobs(store.get());
  *integrity = IntegrityCheck(vfs, path);
  return static_cast<int>(std::count_if(acknowledged.begin(), acknowledged.end(),
                                        [&](const std::string& id) { return found.count(id) == 0; }));
}

TEST(CrashConsistency, WithFsyncNoAcknowledgedJobIsLost) {
  std::string integrity;
  EXPECT_EQ(AcknowledgedJobsLostToPowerCuts(/*unsafe_no_fsync=*/false, 50, &integrity), 0);
  EXPECT_EQ(integrity, "ok");
}

// synchronous=OFF: a commit returns before its WAL frames are synced, so a power cut after
// an acknowledged create takes the job with it. If this test fails, the VFS no longer
// drops unsynced writes and the tests above prove nothing.
TEST(CrashConsistency, WithoutFsyncAcknowledgedJobsAreLost) {
  constexpr int kJobs = 50;
  std::string integrity;
  const int lost = AcknowledgedJobsLostToPowerCuts(/*unsafe_no_fsync=*/true, kJobs, &integrity);
  std::printf("without fsync: %d of %d acknowledged jobs lost; integrity_check: %s\n", lost, kJobs,
              integrity.c_str());
  EXPECT_GT(lost, 0);
}

}  // namespace
}  // namespace sorter::storage
