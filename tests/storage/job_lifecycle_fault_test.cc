// The job lifecycle (storage/job_lifecycle.h) when its repository fails: every mutating
// JobStore call is made to fail at each of its writes, at its commit and at each of its
// repository calls, over the real SQLite repository (":memory:") wrapped by
// tests/storage/fault_injecting_job_repository.h. What must hold each time: the call returns
// the injected error, every job reads exactly as before the call, and once the fault is
// cleared the same call succeeds and changes the store. A call that swallowed an error,
// or a transaction that kept the writes before a failed one, fails these tests.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "storage/job_lifecycle.h"
#include "storage/job_store.h"
#include "storage/sqlite_job_repository.h"
#include "tests/storage/fault_injecting_job_repository.h"

namespace sorter::storage {
namespace {

using test_util::FaultInjectingJobRepository;

constexpr int64_t kT0 = 1'700'000'000'000'000;
constexpr int64_t kLease = 30'000'000;
constexpr int64_t kSecond = 1'000'000;
constexpr int64_t kLater = kT0 + 3600 * kSecond;  // every lease of the setups has lapsed

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

NewJob MakeJob(const std::string& request_id, const std::string& hash = "") {
  NewJob j;
  j.tenant = "acme";
  j.request_id = request_id;
  j.kind = "adjustment";
  j.label = "label " + request_id;
  j.spec = std::string("spec\0", 5) + request_id;
  j.result_hash = hash;
  return j;
}

std::vector<NewJob> Points(int n) {
  std::vector<NewJob> out;
  for (int i = 0; i < n; ++i) out.push_back(MakeJob("", "point-" + std::to_string(i)));
  return out;
}

RetryPolicy Policy(int lost, int failed) {
  RetryPolicy p;
  p.max_lost_worker_attempts = lost;
  p.max_failed_run_attempts = failed;
  p.backoff_base_us = kSecond;
  p.max_backoff_us = 60 * kSecond;
  return p;
}

// Every field, so that two snapshots differ wherever any field of any job does.
std::string Describe(const JobRecord& r) {
  std::ostringstream o;
  o << r.id << " seq=" << r.seq << " tenant=" << r.tenant << " request=" << r.request_id << " kind=" << r.kind
    << " label=" << r.label << " priority=" << r.priority << " spec=" << r.spec.size() << ":" << r.spec
    << " state=" << JobStateName(r.state) << " stage=" << r.stage << " progress=" << r.progress.fraction << "/"
    << r.progress.detail << "/" << r.progress.eta_seconds << "/" << r.progress.step_index << "/"
    << r.progress.step_count << " create=" << r.create_time_us << " start=" << r.start_time_us
    << " end=" << r.end_time_us << " update=" << r.update_time_us << " attempts=" << r.attempts
    << " lost=" << r.lost_worker_attempts << " failed=" << r.failed_run_attempts << " not_before=" << r.not_before_us
    << " attempt_start=" << r.attempt_start_us << " max_wall=" << r.max_wall_us
    << " stop=" << static_cast<int>(r.stop_reason) << " worker=" << r.worker_id << " token=" << r.lease_token
    << " lease_expire=" << r.lease_expire_us << " cancel=" << r.cancel_requested << " error=" << r.error_code << ":"
    << r.error_message << " result=" << r.result_file << " parent=" << r.parent_id << " point=" << r.point_index
    << " children=" << r.child_count << " hash=" << r.result_hash << " cached_from=" << r.cached_from
    << " removed=" << r.results_removed_us;
  return o.str();
}

// A store over the fault-injecting repository over SQLite in memory.
struct FaultyStore {
  FaultyStore() {
    std::unique_ptr<JobRepository> base;
    const Status s = OpenSqliteJobRepository(":memory:", SqliteStoreOptions{}, &base);
    EXPECT_TRUE(s.ok()) << s.ToString();
    auto wrapped = std::make_unique<FaultInjectingJobRepository>(std::move(base));
    faults = wrapped.get();
    store = std::make_unique<JobLifecycle>(std::move(wrapped));
  }

  // Everything a client or the server can see of the jobs.
  std::vector<std::string> Snapshot() {
    std::vector<std::string> all;
    for (const char* tenant : {"acme", "globex"}) {
      ListFilter f;
      f.tenant = tenant;
      f.page_size = 1000;
      ListPage page;
      const Status s = store->List(f, &page);
      EXPECT_TRUE(s.ok()) << s.ToString();
      for (const JobRecord& r : page.jobs) all.push_back(Describe(r));
    }
    std::vector<std::string> finishable;
    EXPECT_TRUE(store->ListFinishableParents(&finishable).ok());
    for (const std::string& id : finishable) all.push_back("finishable " + id);
    return all;
  }

  JobRecord MustCreate(const NewJob& j, int64_t now = kT0) {
    JobRecord r;
    bool created = false;
    const Status s = store->Create(j, now, &r, &created);
    EXPECT_TRUE(s.ok() && created) << s.ToString();
    return r;
  }
  JobRecord MustCreateSweep(int points, int64_t now = kT0) {
    NewJob parent = MakeJob("sweep");
    parent.kind = "sweep";
    JobRecord r;
    bool created = false;
    const Status s = store->CreateWithChildren(parent, Points(points), now, &r, &created);
    EXPECT_TRUE(s.ok() && created) << s.ToString();
    return r;
  }
  JobRecord MustLease(int64_t now = kT0) {
    std::optional<JobRecord> leased;
    const Status s = store->LeaseNext("w", kLease, now, &leased);
    EXPECT_TRUE(s.ok() && leased.has_value()) << s.ToString();
    return leased.value_or(JobRecord{});
  }
  void MustSucceed(const NewJob& j, const std::string& file) {
    MustCreate(j);
    const JobRecord l = MustLease();
    EXPECT_TRUE(store->Complete(l.id, l.lease_token, file, kT0 + 1).ok());
  }

  FaultInjectingJobRepository* faults = nullptr;
  std::unique_ptr<JobStore> store;
};

// A mutating call and the state it starts from: `prepare` builds the state in a fresh
// store and returns the call, which may be made more than once.
using MutatingCall = std::function<Status()>;
struct Scenario {
  std::string name;
  std::function<MutatingCall(FaultyStore*)> prepare;
};

// Makes the scenario's call meet the fault that `inject` sets, in a fresh store.
void ExpectFaultLeavesNoTrace(const Scenario& scenario, const std::string& where,
                              const std::function<void(FaultInjectingJobRepository*)>& inject) {
  SCOPED_TRACE(scenario.name + ", fault at " + where);
  FaultyStore env;
  const MutatingCall call = scenario.prepare(&env);
  const std::vector<std::string> before = env.Snapshot();
  inject(env.faults);
  const Status failed = call();
  env.faults->Clear();
  EXPECT_EQ(failed.code(), Status::Code::kIoError) << failed.ToString();
  EXPECT_EQ(failed.message(), env.faults->fault().message()) << "the injected error, unchanged";
  EXPECT_EQ(env.Snapshot(), before) << "a failed call must leave every job as it was";
  const Status again = call();
  EXPECT_TRUE(again.ok()) << "after the fault is cleared: " << again.ToString();
  EXPECT_NE(env.Snapshot(), before) << "the call, now successful, changes the store";
}

// Every write position, the commit and every repository call of the scenario's call.
void CheckEveryFault(const Scenario& scenario) {
  int64_t calls = 0, writes = 0;
  {
    FaultyStore probe;
    const MutatingCall call = scenario.prepare(&probe);
    const int64_t calls_before = probe.faults->calls(), writes_before = probe.faults->writes();
    const Status s = call();
    ASSERT_TRUE(s.ok()) << scenario.name << " without faults: " << s.ToString();
    calls = probe.faults->calls() - calls_before;
    writes = probe.faults->writes() - writes_before;
  }
  ASSERT_GT(writes, 0) << scenario.name << " writes nothing";
  for (int64_t n = 1; n <= writes; ++n) {
    ExpectFaultLeavesNoTrace(scenario, "write " + std::to_string(n) + " of " + std::to_string(writes),
                             [n](FaultInjectingJobRepository* f) { f->FailNthWrite(n); });
  }
  ExpectFaultLeavesNoTrace(scenario, "the commit", [](FaultInjectingJobRepository* f) { f->FailNextCommit(); });
  for (int64_t n = 0; n < calls; ++n) {
    ExpectFaultLeavesNoTrace(scenario, "repository call " + std::to_string(n + 1) + " of " + std::to_string(calls),
                             [n](FaultInjectingJobRepository* f) { f->FailEveryCallAfter(n); });
  }
}

TEST(JobLifecycleFault, Create) {
  CheckEveryFault({"Create", [](FaultyStore* env) -> MutatingCall {
                     env->MustCreate(MakeJob("existing"));
                     return [env] {
                       NewJob j = MakeJob("new");
                       j.max_queued_jobs = 10;
                       JobRecord r;
                       bool created = false;
                       return env->store->Create(j, kT0 + 1, &r, &created);
                     };
                   }});
}

TEST(JobLifecycleFault, CreateServedFromTheCache) {
  CheckEveryFault({"Create (cache hit)", [](FaultyStore* env) -> MutatingCall {
                     env->MustSucceed(MakeJob("source", "hash"), "source.h5");
                     return [env] {
                       NewJob j = MakeJob("hit", "hash");
                       j.use_cache = true;
                       j.max_queued_jobs = 1;
                       JobRecord r;
                       bool created = false;
                       return env->store->Create(j, kT0 + 2, &r, &created);
                     };
                   }});
}

TEST(JobLifecycleFault, CreateWithChildren) {
  CheckEveryFault({"CreateWithChildren", [](FaultyStore* env) -> MutatingCall {
                     env->MustSucceed(MakeJob("point", "point-1"), "p1.h5");  // point 1 is a cache hit
                     return [env] {
                       NewJob parent = MakeJob("sweep");
                       parent.kind = "sweep";
                       parent.use_cache = true;
                       parent.max_queued_jobs = 10;
                       JobRecord r;
                       bool created = false;
                       return env->store->CreateWithChildren(parent, Points(3), kT0 + 2, &r, &created);
                     };
                   }});
}

TEST(JobLifecycleFault, LeaseNextOfAPointStartsItsSweep) {
  CheckEveryFault({"LeaseNext", [](FaultyStore* env) -> MutatingCall {
                     env->MustCreateSweep(2);
                     return [env] {
                       LeaseLimits limits;
                       limits.max_running_per_tenant["acme"] = 5;
                       std::optional<JobRecord> leased;
                       return env->store->LeaseNext("w", kLease, kT0 + 1, &leased, limits);
                     };
                   }});
}

// A job leased by the setup, and its token.
struct Leased {
  std::string id, token;
};
Leased LeaseOne(FaultyStore* env) {
  env->MustCreate(MakeJob("r"));
  const JobRecord l = env->MustLease();
  return {l.id, l.lease_token};
}

TEST(JobLifecycleFault, Heartbeat) {
  CheckEveryFault({"Heartbeat", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] {
                       JobProgress p;
                       p.fraction = 0.5;
                       p.detail = "halfway";
                       bool cancel = false;
                       return env->store->Heartbeat(l.id, l.token, 4, p, kLease, kT0 + 10, &cancel);
                     };
                   }});
}

TEST(JobLifecycleFault, Complete) {
  CheckEveryFault({"Complete", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] { return env->store->Complete(l.id, l.token, "r.h5", kT0 + 10); };
                   }});
}

// Retention marks every job naming the file: the one that ran and its cache hit (two writes).
TEST(JobLifecycleFault, MarkResultRemovedOfAFileSharedByACacheHit) {
  CheckEveryFault({"MarkResultRemoved", [](FaultyStore* env) -> MutatingCall {
                     env->MustSucceed(MakeJob("ran", "h"), "r.h5");
                     NewJob hit = MakeJob("hit", "h");
                     hit.use_cache = true;
                     EXPECT_EQ(env->MustCreate(hit, kT0 + 2).cached_from.empty(), false);
                     return [env] { return env->store->MarkResultRemoved("r.h5", kT0 + 20, nullptr); };
                   }});
}

TEST(JobLifecycleFault, Fail) {
  CheckEveryFault({"Fail", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] { return env->store->Fail(l.id, l.token, 3, "bad", kT0 + 10); };
                   }});
}

TEST(JobLifecycleFault, FailTransientRequeues) {
  CheckEveryFault({"FailTransient (retry)", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] {
                       JobState to;
                       return env->store->FailTransient(l.id, l.token, 7, "disk full", Policy(5, 5), kT0 + 10, &to);
                     };
                   }});
}

TEST(JobLifecycleFault, FailTransientDeadLetters) {
  CheckEveryFault({"FailTransient (dead letter)", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] {
                       JobState to;
                       return env->store->FailTransient(l.id, l.token, 7, "disk full", Policy(5, 1), kT0 + 10, &to);
                     };
                   }});
}

TEST(JobLifecycleFault, AcknowledgeCancel) {
  CheckEveryFault({"AcknowledgeCancel", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     JobRecord r;
                     EXPECT_TRUE(env->store->RequestCancel("acme", l.id, kT0 + 1, &r).ok());
                     return [env, l] { return env->store->AcknowledgeCancel(l.id, l.token, kT0 + 10); };
                   }});
}

TEST(JobLifecycleFault, RequestCancelOfAQueuedAndOfARunningJob) {
  CheckEveryFault({"RequestCancel (queued)", [](FaultyStore* env) -> MutatingCall {
                     const std::string id = env->MustCreate(MakeJob("q")).id;
                     return [env, id] {
                       JobRecord r;
                       return env->store->RequestCancel("acme", id, kT0 + 10, &r);
                     };
                   }});
  CheckEveryFault({"RequestCancel (running)", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     return [env, l] {
                       JobRecord r;
                       return env->store->RequestCancel("acme", l.id, kT0 + 10, &r);
                     };
                   }});
}

// The cascade: a queued point cancelled, a running point asked to stop, a finished point
// left alone, the sweep marked.
TEST(JobLifecycleFault, RequestCancelOfASweepCascades) {
  CheckEveryFault({"RequestCancel (sweep)", [](FaultyStore* env) -> MutatingCall {
                     const std::string id = env->MustCreateSweep(3).id;
                     const JobRecord done = env->MustLease(kT0 + 1);
                     EXPECT_TRUE(env->store->Complete(done.id, done.lease_token, "p0.h5", kT0 + 2).ok());
                     env->MustLease(kT0 + 3);
                     return [env, id] {
                       JobRecord r;
                       return env->store->RequestCancel("acme", id, kT0 + 10, &r);
                     };
                   }});
}

TEST(JobLifecycleFault, RetryOfADeadLetter) {
  CheckEveryFault({"Retry (dead letter)", [](FaultyStore* env) -> MutatingCall {
                     const Leased l = LeaseOne(env);
                     JobState to;
                     EXPECT_TRUE(env->store->FailTransient(l.id, l.token, 7, "x", Policy(5, 1), kT0 + 1, &to).ok());
                     return [env, l] {
                       JobRecord r;
                       return env->store->Retry("acme", l.id, kT0 + 10, &r);
                     };
                   }});
}

// A sweep ended FAILED with a failed and a dead-lettered point.
std::string EndedSweep(FaultyStore* env, std::string* failed_point) {
  const std::string id = env->MustCreateSweep(3).id;
  const JobRecord a = env->MustLease(kT0 + 1), b = env->MustLease(kT0 + 1), c = env->MustLease(kT0 + 1);
  JobState to;
  EXPECT_TRUE(env->store->Complete(a.id, a.lease_token, "a.h5", kT0 + 2).ok());
  EXPECT_TRUE(env->store->Fail(b.id, b.lease_token, 3, "bad point", kT0 + 2).ok());
  EXPECT_TRUE(env->store->FailTransient(c.id, c.lease_token, 7, "disk", Policy(5, 1), kT0 + 2, &to).ok());
  bool finished = false;
  EXPECT_TRUE(env->store->FinishParent(id, JobState::kFailed, 3, "2 of 3", "t.h5", kT0 + 3, &finished).ok());
  EXPECT_TRUE(finished);
  *failed_point = b.id;
  return id;
}

TEST(JobLifecycleFault, RetryOfASweepAndOfAPointOfAnEndedSweep) {
  CheckEveryFault({"Retry (sweep)", [](FaultyStore* env) -> MutatingCall {
                     std::string point;
                     const std::string id = EndedSweep(env, &point);
                     return [env, id] {
                       JobRecord r;
                       return env->store->Retry("acme", id, kT0 + 10, &r);
                     };
                   }});
  CheckEveryFault({"Retry (point, reopens its sweep)", [](FaultyStore* env) -> MutatingCall {
                     std::string point;
                     EndedSweep(env, &point);
                     return [env, point] {
                       JobRecord r;
                       return env->store->Retry("acme", point, kT0 + 10, &r);
                     };
                   }});
}

// Three lapsed leases, one of each outcome: cancelled, dead-lettered, queued again.
TEST(JobLifecycleFault, ReclaimExpiredLeases) {
  CheckEveryFault({"ReclaimExpiredLeases", [](FaultyStore* env) -> MutatingCall {
                     const RetryPolicy policy = Policy(2, 5);
                     env->MustCreate(MakeJob("lost once"));
                     env->MustLease();
                     std::vector<JobTransition> t;
                     EXPECT_TRUE(env->store->ReclaimExpiredLeases(policy, kT0 + kLease + 1, &t).ok());
                     const int64_t now = kT0 + kLease + 1 + policy.backoff_base_us;
                     env->MustCreate(MakeJob("cancelled"), now);
                     env->MustCreate(MakeJob("fresh"), now);
                     env->MustLease(now);
                     const JobRecord cancelled = env->MustLease(now);
                     env->MustLease(now);
                     JobRecord r;
                     EXPECT_TRUE(env->store->RequestCancel("acme", cancelled.id, now, &r).ok());
                     return [env, policy] {
                       std::vector<JobTransition> out;
                       return env->store->ReclaimExpiredLeases(policy, kLater, &out);
                     };
                   }});
}

TEST(JobLifecycleFault, StopOverdue) {
  CheckEveryFault({"StopOverdue", [](FaultyStore* env) -> MutatingCall {
                     NewJob own = MakeJob("own limit");
                     own.max_wall_us = 5 * kSecond;
                     env->MustCreate(own);
                     env->MustCreate(MakeJob("default limit"));
                     env->MustCreate(MakeJob("already cancelled"));
                     env->MustLease();
                     env->MustLease();
                     const JobRecord cancelled = env->MustLease();
                     JobRecord r;
                     EXPECT_TRUE(env->store->RequestCancel("acme", cancelled.id, kT0 + 1, &r).ok());
                     return [env] {
                       std::vector<std::string> ids;
                       return env->store->StopOverdue(10 * kSecond, kT0 + 20 * kSecond, &ids);
                     };
                   }});
}

TEST(JobLifecycleFault, FinishParent) {
  CheckEveryFault({"FinishParent", [](FaultyStore* env) -> MutatingCall {
                     const std::string id = env->MustCreateSweep(2).id;
                     for (int i = 0; i < 2; ++i) {
                       const JobRecord l = env->MustLease(kT0 + 1);
                       EXPECT_TRUE(env->store->Complete(l.id, l.lease_token, l.id + ".h5", kT0 + 2).ok());
                     }
                     return [env, id] {
                       bool finished = false;
                       return env->store->FinishParent(id, JobState::kSucceeded, 0, "", "t.h5", kT0 + 10, &finished);
                     };
                   }});
}

// With no fault injected, the wrapper is transparent: the lifecycle keeps the JobStore
// contract over it (the full contract is tested over SQLite in job_store_test.cc and its
// siblings).
TEST(JobLifecycleFault, WithoutFaultsTheContractHolds) {
  FaultyStore env;
  JobStore* store = env.store.get();
  const JobRecord a = env.MustCreate(MakeJob("a", "hash-a"));
  EXPECT_EQ(a.state, JobState::kQueued);
  JobRecord again;
  bool created = true;
  ASSERT_OK(store->Create(MakeJob("a"), kT0 + 1, &again, &created));
  EXPECT_FALSE(created);
  EXPECT_EQ(again.id, a.id);
  EXPECT_EQ(store->Get("globex", a.id, &again).code(), Status::Code::kNotFound);

  // Lease, fencing, heartbeat, completion.
  const JobRecord l = env.MustLease(kT0 + 2);
  EXPECT_EQ(l.id, a.id);
  EXPECT_EQ(l.attempts, 1);
  bool cancel = true;
  ASSERT_OK(store->Heartbeat(l.id, l.lease_token, 4, JobProgress{}, kLease, kT0 + 3, &cancel));
  EXPECT_FALSE(cancel);
  EXPECT_EQ(store->Complete(l.id, "not the token", "x.h5", kT0 + 4).code(), Status::Code::kFailedPrecondition);
  ASSERT_OK(store->Complete(l.id, l.lease_token, "a.h5", kT0 + 4));
  ASSERT_OK(store->GetById(a.id, &again));
  EXPECT_EQ(again.state, JobState::kSucceeded);
  EXPECT_EQ(again.result_file, "a.h5");

  // The cache and the queued quota.
  NewJob hit = MakeJob("hit", "hash-a");
  hit.use_cache = true;
  EXPECT_EQ(env.MustCreate(hit).cached_from, a.id);
  NewJob limited = MakeJob("limited");
  limited.max_queued_jobs = 1;
  env.MustCreate(limited);
  limited.request_id = "over";
  const Status refused = store->Create(limited, kT0, &again, &created);
  EXPECT_EQ(refused.code(), Status::Code::kResourceExhausted);
  EXPECT_EQ(refused.message(), "quota max_queued_jobs of tenant acme: limit 1, in use 1, this job needs 1 more");

  // A lost worker, its backoff, a transient failure, the dead letter and Retry.
  const JobRecord lost = env.MustLease(kT0 + 5);
  std::vector<JobTransition> t;
  ASSERT_OK(store->ReclaimExpiredLeases(Policy(5, 1), lost.lease_expire_us + 1, &t));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].state, JobState::kQueued);
  EXPECT_EQ(t[0].not_before_us, lost.lease_expire_us + 1 + kSecond);
  const JobRecord second = env.MustLease(t[0].not_before_us);
  EXPECT_EQ(second.id, lost.id);
  JobState to;
  ASSERT_OK(store->FailTransient(second.id, second.lease_token, 7, "disk", Policy(5, 1), kLater, &to));
  EXPECT_EQ(to, JobState::kDeadLetter);
  ASSERT_OK(store->Retry("acme", second.id, kLater, &again));
  EXPECT_EQ(again.state, JobState::kQueued);
  EXPECT_EQ(again.attempts, 2);
  EXPECT_EQ(again.lost_worker_attempts, 0);

  // A wall-time stop.
  const JobRecord overdue = env.MustLease(kLater);
  std::vector<std::string> stopped;
  ASSERT_OK(store->StopOverdue(kSecond, kLater + 2 * kSecond, &stopped));
  EXPECT_EQ(stopped, std::vector<std::string>{overdue.id});
  ASSERT_OK(store->AcknowledgeCancel(overdue.id, overdue.lease_token, kLater + 3 * kSecond));
  ASSERT_OK(store->GetById(overdue.id, &again));
  EXPECT_EQ(again.state, JobState::kFailed);
  EXPECT_EQ(again.stop_reason, StopReason::kWallTime);

  // A sweep: derived progress, cancel cascade, finishing.
  const JobRecord sweep = env.MustCreateSweep(2, kLater);
  EXPECT_EQ(sweep.progress.detail, "0/2 points done");
  const JobRecord point = env.MustLease(kLater);
  EXPECT_EQ(point.parent_id, sweep.id);
  ASSERT_OK(store->RequestCancel("acme", sweep.id, kLater + 1, &again));
  EXPECT_TRUE(again.cancel_requested);
  EXPECT_EQ(again.state, JobState::kRunning);
  EXPECT_EQ(again.progress.detail, "1/2 points done") << "the queued point was cancelled at once";
  int64_t open = -1;
  ASSERT_OK(store->CountOpenChildren(sweep.id, &open));
  EXPECT_EQ(open, 1);
  ASSERT_OK(store->AcknowledgeCancel(point.id, point.lease_token, kLater + 2));
  std::vector<std::string> finishable;
  ASSERT_OK(store->ListFinishableParents(&finishable));
  EXPECT_EQ(finishable, std::vector<std::string>{sweep.id});
  bool finished = false;
  ASSERT_OK(store->FinishParent(sweep.id, JobState::kCancelled, 1, "cancelled", "", kLater + 3, &finished));
  EXPECT_TRUE(finished);

  // Paging and counts.
  ListFilter f;
  f.tenant = "acme";
  f.page_size = 2;
  ListPage page;
  ASSERT_OK(store->List(f, &page));
  EXPECT_EQ(page.jobs.size(), 2u);
  EXPECT_EQ(page.next_after_seq, page.jobs.back().seq);
  std::map<JobState, int64_t> counts;
  ASSERT_OK(store->CountByState(&counts));
  EXPECT_EQ(counts[JobState::kCancelled], 3);  // the sweep and both points
  EXPECT_EQ(env.faults->fault().code(), Status::Code::kOk) << "nothing was injected";
}

}  // namespace
}  // namespace sorter::storage
