// The job lifecycle through a real in-process gRPC server on a real SQLite file
// (tests/server/test_server.h; docs/job-lifecycle.md): retry classes, backoff, the dead
// letter and RetryJob, wall-time limits, the result cache, and the quotas under
// concurrency, with the metrics each of them counts.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/auth_config.h"
#include "server/job_convert.h"
#include "server/job_quotas.h"
#include "server/metrics.h"
#include "server/worker_service.h"
#include "scenario/job_cost.h"
#include "storage/result_tables.h"
#include "tests/server/test_server.h"

namespace sorter::server {
namespace {

using namespace std::chrono_literals;
using test::MinimalSpec;
using test::TestServer;
using test::TestServerOptions;
using Clock = std::chrono::steady_clock;

// google.rpc codes as workers send them.
constexpr int kInvalidArgument = 3;
constexpr int kDeadlineExceeded = 4;
constexpr int kResourceExhausted = 8;
constexpr int kFailedPrecondition = 9;
constexpr int kInternal = 13;
constexpr int kUnavailable = 14;

// Optional bearer token on a call (auth-enabled servers).
void WithToken(grpc::ClientContext* ctx, const std::string& token) {
  if (!token.empty()) ctx->AddMetadata("authorization", "Bearer " + token);
}

grpc::Status Create(TestServer& server, const v1::JobSpec& spec, v1::Job* job, const std::string& request_id = "",
                    bool skip_cache = false, const std::string& token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::CreateJobRequest req;
  *req.mutable_spec() = spec;
  req.set_request_id(request_id);
  req.set_skip_cache(skip_cache);
  return server.sorter().CreateJob(&ctx, req, job);
}

grpc::Status Retry(TestServer& server, const std::string& id, v1::Job* job, const std::string& token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::RetryJobRequest req;
  req.set_id(id);
  return server.sorter().RetryJob(&ctx, req, job);
}

v1::Job GetJob(TestServer& server, const std::string& id, const std::string& token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job job;
  const grpc::Status s = server.sorter().GetJob(&ctx, req, &job);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return job;
}

struct Leased {
  bool leased = false;
  v1::Job job;
  std::string token;
};

Leased Lease(TestServer& server, const std::string& worker_token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, worker_token);
  v1::LeaseJobRequest req;
  req.set_worker_id("w1");
  v1::LeaseJobResponse resp;
  const grpc::Status s = server.worker().LeaseJob(&ctx, req, &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return {resp.leased(), resp.job(), resp.lease_token()};
}

grpc::Status FailJob(TestServer& server, const Leased& l, int code, const std::string& message,
                     bool cancelled = false, const std::string& worker_token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, worker_token);
  v1::FailJobRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.job.id());
  req.set_lease_token(l.token);
  req.set_cancelled(cancelled);
  req.mutable_error()->set_code(code);
  req.mutable_error()->set_message(message);
  v1::FailJobResponse resp;
  return server.worker().FailJob(&ctx, req, &resp);
}

grpc::Status Heartbeat(TestServer& server, const Leased& l, v1::HeartbeatResponse* resp) {
  grpc::ClientContext ctx;
  v1::HeartbeatRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.job.id());
  req.set_lease_token(l.token);
  req.set_stage(v1::JOB_STAGE_SIMULATING);
  req.mutable_progress()->set_fraction(0.5);
  return server.worker().Heartbeat(&ctx, req, resp);
}

// Uploads a real result file for the leased job (CompleteJob, the worker's way).
grpc::Status Complete(TestServer& server, const Leased& l, const std::string& worker_token = "") {
  v1::Results results;
  results.mutable_provenance()->set_engine_version("0.1.0");
  results.mutable_provenance()->set_git_commit("abc");
  results.mutable_provenance()->set_created_utc("2026-12-14T08:00:00Z");
  results.mutable_provenance()->set_host("test-host");
  v1::AdjustmentRow* row = results.mutable_adjustment()->add_rows();
  row->set_material("brick");
  row->set_belt_velocity(1.3);
  results.mutable_adjustment()->mutable_work_precision()->set_material("brick");
  const std::string path = server.dir().File("upload-" + l.job.id() + ".h5");
  if (Status s = storage::WriteResultFile(path, l.job.id(), "adjustment", "{}", results); !s.ok()) {
    return grpc::Status(grpc::StatusCode::INTERNAL, s.ToString());
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  grpc::ClientContext ctx;
  WithToken(&ctx, worker_token);
  v1::CompleteJobResponse resp;
  auto writer = server.worker().CompleteJob(&ctx, &resp);
  v1::CompleteJobChunk header;
  header.mutable_header()->set_worker_id("w1");
  header.mutable_header()->set_job_id(l.job.id());
  header.mutable_header()->set_lease_token(l.token);
  header.mutable_header()->set_file_size(bytes.size());
  writer->Write(header);
  v1::CompleteJobChunk data;
  data.set_data(bytes);
  writer->Write(data);
  writer->WritesDone();
  return writer->Finish();
}

// Polls GetJob until `pred` holds or `timeout` passes; returns the last job read.
template <class Pred>
v1::Job WaitForJob(TestServer& server, const std::string& id, Pred pred, std::chrono::milliseconds timeout = 10s) {
  const auto until = Clock::now() + timeout;
  v1::Job job = GetJob(server, id);
  while (!pred(job) && Clock::now() < until) {
    std::this_thread::sleep_for(20ms);
    job = GetJob(server, id);
  }
  return job;
}

// The states of a WatchJob stream to its end.
std::vector<v1::JobState> WatchStates(TestServer& server, const std::string& id, grpc::Status* status) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + 10s);
  v1::WatchJobRequest req;
  req.set_id(id);
  auto reader = server.sorter().WatchJob(&ctx, req);
  std::vector<v1::JobState> states;
  v1::Job job;
  while (reader->Read(&job)) states.push_back(job.state());
  *status = reader->Finish();
  return states;
}

storage::RetryPolicy Policy(int lost, int failed, int64_t base_us, int64_t max_us) {
  storage::RetryPolicy p;
  p.max_lost_worker_attempts = lost;
  p.max_failed_run_attempts = failed;
  p.backoff_base_us = base_us;
  p.max_backoff_us = max_us;
  return p;
}

v1::JobSpec SpecNamed(const std::string& name) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->set_name(name);
  return spec;
}

class JobLifecycle : public ::testing::Test {
 protected:
  void SetUp() override { ServerMetrics::Global().ResetForTest(); }
  static ServerMetrics::Snapshot Metrics() { return ServerMetrics::Global().Read(); }
  // Jobs of kind adjustment observed ending in `state`.
  static long long DurationCount(const std::string& state) {
    const auto durations = Metrics().durations;
    const auto it = durations.find({"adjustment", state});
    return it == durations.end() ? 0 : it->second.count;
  }
};

// ---- retry classes -------------------------------------------------------------------

TEST(RetryClasses, TransientCodesAreTheWorkersOrHostsTrouble) {
  for (int code : {0, 2, 8, 10, 13, 14, 15}) EXPECT_TRUE(IsTransientJobError(code)) << code;
  // INVALID_ARGUMENT, FAILED_PRECONDITION (numerical trouble) and the rest would recur.
  for (int code : {1, 3, 4, 5, 6, 7, 9, 11, 12, 16, 99, -1}) EXPECT_FALSE(IsTransientJobError(code)) << code;
}

TEST_F(JobLifecycle, ATransientFailureIsRetriedAfterItsBackoff) {
  TestServerOptions options;
  options.retry = Policy(5, 3, 400'000, 10'000'000);  // 0.4 s, then 0.8 s
  TestServer server(options);
  const v1::Job job = server.Create(MinimalSpec());
  const Leased first = Lease(server);
  ASSERT_TRUE(first.leased);
  ASSERT_GRPC_OK(FailJob(server, first, kUnavailable, "disk full: /scratch"));

  const v1::Job queued = GetJob(server, job.id());
  EXPECT_EQ(queued.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(queued.failed_run_attempts(), 1);
  EXPECT_EQ(queued.lost_worker_attempts(), 0);
  EXPECT_EQ(queued.attempts(), 1);
  ASSERT_TRUE(queued.has_not_before());
  EXPECT_EQ(queued.error().code(), kUnavailable) << "a waiting retry shows its last error";
  EXPECT_EQ(queued.error().message(), "disk full: /scratch");
  EXPECT_EQ(queued.stage(), v1::JOB_STAGE_QUEUED);
  EXPECT_EQ(Metrics().retries["failed_run"], 1);

  // Not before its not_before.
  EXPECT_FALSE(Lease(server).leased) << "leased during its backoff";
  std::this_thread::sleep_for(450ms);
  const Leased second = Lease(server);
  ASSERT_TRUE(second.leased);
  EXPECT_EQ(second.job.id(), job.id());
  EXPECT_EQ(second.job.attempts(), 2);
  EXPECT_FALSE(second.job.has_not_before());
  ASSERT_GRPC_OK(Complete(server, second));
  const v1::Job done = GetJob(server, job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_FALSE(done.has_error());
  EXPECT_EQ(done.failed_run_attempts(), 1);
  const auto durations = Metrics().durations;
  const auto it = durations.find({"adjustment", "SUCCEEDED"});
  ASSERT_NE(it, durations.end());
  EXPECT_EQ(it->second.count, 1);
}

TEST_F(JobLifecycle, PermanentFailuresEndTheJobAtOnce) {
  TestServer server;
  for (int code : {kInvalidArgument, kFailedPrecondition}) {
    const v1::Job job = server.Create(MinimalSpec());
    const Leased l = Lease(server);
    ASSERT_EQ(l.job.id(), job.id());
    ASSERT_GRPC_OK(FailJob(server, l, code, "the time step is unstable"));
    const v1::Job failed = GetJob(server, job.id());
    EXPECT_EQ(failed.state(), v1::JOB_STATE_FAILED) << code;
    EXPECT_EQ(failed.error().code(), code);
    EXPECT_EQ(failed.failed_run_attempts(), 0);
    EXPECT_FALSE(Lease(server).leased) << "never retried";
  }
  EXPECT_TRUE(Metrics().retries.empty());
  EXPECT_EQ(DurationCount("FAILED"), 2);
}

TEST_F(JobLifecycle, TransientFailuresEndInTheDeadLetterAndWatchersSeeIt) {
  TestServerOptions options;
  options.retry = Policy(5, 2, 0, 0);
  TestServer server(options);
  const v1::Job job = server.Create(MinimalSpec());
  ASSERT_GRPC_OK(FailJob(server, Lease(server), kInternal, "engine crashed"));
  const Leased l = Lease(server);
  ASSERT_TRUE(l.leased);
  grpc::Status watch;
  std::vector<v1::JobState> states;
  std::thread watcher([&] { states = WatchStates(server, job.id(), &watch); });
  std::this_thread::sleep_for(100ms);
  ASSERT_GRPC_OK(FailJob(server, l, kResourceExhausted, "No space left on device"));
  watcher.join();
  ASSERT_GRPC_OK(watch);
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.back(), v1::JOB_STATE_DEAD_LETTER) << "the stream ends on the dead letter";

  const v1::Job dead = GetJob(server, job.id());
  EXPECT_EQ(dead.state(), v1::JOB_STATE_DEAD_LETTER);
  EXPECT_EQ(dead.stage(), v1::JOB_STAGE_DONE);
  EXPECT_EQ(dead.failed_run_attempts(), 2);
  EXPECT_EQ(dead.error().code(), kResourceExhausted);
  EXPECT_EQ(dead.error().message(), "the run failed 2 times with a transient error (max_failed_run_attempts = 2); "
                                    "last error: No space left on device");
  EXPECT_TRUE(dead.has_end_time());
  EXPECT_FALSE(Lease(server).leased);
  EXPECT_EQ(Metrics().dead_letters, 1);
  EXPECT_EQ(Metrics().retries["failed_run"], 1);
  EXPECT_EQ(DurationCount("DEAD_LETTER"), 1);

  v1::ListJobsResponse list;
  ASSERT_GRPC_OK(server.List(10, "", "state=DEAD_LETTER", &list));
  ASSERT_EQ(list.jobs_size(), 1);
  EXPECT_EQ(list.jobs(0).id(), job.id());
}

TEST_F(JobLifecycle, LostWorkersAreRetriedWithBackoffThenDeadLettered) {
  TestServerOptions options;
  options.lease = 200ms;
  options.run_reaper = true;
  options.reaper_period = 50ms;
  options.retry = Policy(2, 5, 300'000, 10'000'000);
  TestServer server(options);
  const v1::Job job = server.Create(MinimalSpec());
  ASSERT_TRUE(Lease(server).leased);
  // The worker vanishes: the reaper re-queues the job with the lost-worker backoff.
  const v1::Job queued =
      WaitForJob(server, job.id(), [](const v1::Job& j) { return j.state() == v1::JOB_STATE_QUEUED; });
  ASSERT_EQ(queued.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(queued.lost_worker_attempts(), 1);
  EXPECT_EQ(queued.failed_run_attempts(), 0);
  EXPECT_TRUE(queued.has_not_before());
  EXPECT_FALSE(queued.has_error()) << "a lost worker reported nothing";
  EXPECT_FALSE(Lease(server).leased) << "leased during its backoff";
  const auto until = Clock::now() + 5s;
  Leased again;
  while (!again.leased && Clock::now() < until) {
    std::this_thread::sleep_for(50ms);
    again = Lease(server);
  }
  ASSERT_TRUE(again.leased);
  EXPECT_EQ(again.job.attempts(), 2);
  // Lost again: max_lost_worker_attempts = 2 is used up.
  const v1::Job dead =
      WaitForJob(server, job.id(), [](const v1::Job& j) { return j.state() == v1::JOB_STATE_DEAD_LETTER; });
  ASSERT_EQ(dead.state(), v1::JOB_STATE_DEAD_LETTER);
  EXPECT_EQ(dead.lost_worker_attempts(), 2);
  EXPECT_EQ(dead.error().code(), kUnavailable);
  EXPECT_NE(dead.error().message().find("max_lost_worker_attempts = 2"), std::string::npos) << dead.error().message();
  const ServerMetrics::Snapshot m = Metrics();
  EXPECT_EQ(m.lease_expiries, 2);
  EXPECT_EQ(m.retries.at("lost_worker"), 1);
  EXPECT_EQ(m.dead_letters, 1);
}

TEST_F(JobLifecycle, RetryJobQueuesADeadLetterAgainWithCountersReset) {
  TestServerOptions options;
  options.retry = Policy(5, 1, 0, 0);
  TestServer server(options);
  const v1::Job job = server.Create(MinimalSpec());
  ASSERT_GRPC_OK(FailJob(server, Lease(server), kUnavailable, "db unavailable"));
  ASSERT_EQ(GetJob(server, job.id()).state(), v1::JOB_STATE_DEAD_LETTER);

  v1::Job retried;
  ASSERT_GRPC_OK(Retry(server, job.name(), &retried));  // the resource name works, as the id does
  EXPECT_EQ(retried.id(), job.id());
  EXPECT_EQ(retried.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(retried.failed_run_attempts(), 0);
  EXPECT_EQ(retried.lost_worker_attempts(), 0);
  EXPECT_EQ(retried.attempts(), 1) << "the total is kept";
  EXPECT_FALSE(retried.has_error());
  EXPECT_FALSE(retried.has_end_time());
  const Leased l = Lease(server);
  ASSERT_TRUE(l.leased);
  EXPECT_EQ(l.job.attempts(), 2);

  // Only FAILED and DEAD_LETTER jobs can be retried.
  grpc::Status s = Retry(server, job.id(), &retried);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("RUNNING"), std::string::npos) << s.error_message();
  ASSERT_GRPC_OK(FailJob(server, l, kInvalidArgument, "bad"));
  ASSERT_GRPC_OK(Retry(server, job.id(), &retried));
  EXPECT_EQ(retried.state(), v1::JOB_STATE_QUEUED) << "FAILED too";
  EXPECT_EQ(Retry(server, job.id(), &retried).error_code(), grpc::StatusCode::FAILED_PRECONDITION) << "QUEUED";
  EXPECT_EQ(Retry(server, "", &retried).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Retry(server, "j0000000000000000", &retried).error_code(), grpc::StatusCode::NOT_FOUND);
}

// ---- wall-time limits ----------------------------------------------------------------

TEST_F(JobLifecycle, ARunPastItsWallTimeLimitIsStoppedAndEndsDeadlineExceeded) {
  TestServerOptions options;
  options.run_reaper = true;
  options.reaper_period = 50ms;
  TestServer server(options);
  v1::JobSpec spec = MinimalSpec();
  spec.set_max_wall_seconds(0.3);
  const v1::Job job = server.Create(spec);
  const Leased l = Lease(server);
  ASSERT_TRUE(l.leased);
  v1::HeartbeatResponse hb;
  ASSERT_GRPC_OK(Heartbeat(server, l, &hb));
  EXPECT_FALSE(hb.cancel_requested()) << "within its limit";
  const auto until = Clock::now() + 5s;
  while (!hb.cancel_requested() && Clock::now() < until) {
    std::this_thread::sleep_for(50ms);
    ASSERT_GRPC_OK(Heartbeat(server, l, &hb));
  }
  ASSERT_TRUE(hb.cancel_requested()) << "the server asks the worker to stop";
  EXPECT_TRUE(GetJob(server, job.id()).cancel_requested());
  EXPECT_EQ(GetJob(server, job.id()).state(), v1::JOB_STATE_RUNNING) << "until the worker acknowledges";

  ASSERT_GRPC_OK(FailJob(server, l, 1, "cancelled", /*cancelled=*/true));
  const v1::Job failed = GetJob(server, job.id());
  EXPECT_EQ(failed.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(failed.error().code(), kDeadlineExceeded);
  EXPECT_EQ(failed.error().message(),
            "the run exceeded its wall-time limit of 0.3 s (spec.max_wall_seconds); it was stopped and is not retried");
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(Lease(server).leased) << "not retried";
  EXPECT_EQ(DurationCount("FAILED"), 1);
}

TEST_F(JobLifecycle, TheServerDefaultLimitAppliesAndAnUnacknowledgedStopEndsWithTheLease) {
  TestServerOptions options;
  options.run_reaper = true;
  options.reaper_period = 50ms;
  options.lease = 400ms;
  options.default_max_wall_us = 200'000;
  TestServer server(options);
  const v1::Job job = server.Create(MinimalSpec());
  const Leased l = Lease(server);
  ASSERT_TRUE(l.leased);
  // The worker keeps heartbeating but never stops: its lease is no longer extended.
  v1::HeartbeatResponse hb;
  const auto until = Clock::now() + 5s;
  v1::Job now = GetJob(server, job.id());
  while (now.state() == v1::JOB_STATE_RUNNING && Clock::now() < until) {
    Heartbeat(server, l, &hb);
    std::this_thread::sleep_for(50ms);
    now = GetJob(server, job.id());
  }
  EXPECT_EQ(now.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(now.error().code(), kDeadlineExceeded);
  EXPECT_NE(now.error().message().find("0.2 s (sorterd --max-job-wall-seconds)"), std::string::npos)
      << now.error().message();
  EXPECT_EQ(now.lost_worker_attempts(), 0);
  EXPECT_EQ(Metrics().lease_expiries, 1);
  EXPECT_TRUE(Metrics().retries.empty());
}

TEST_F(JobLifecycle, MaxWallSecondsIsValidated) {
  TestServer server;
  for (double bad : {-1.0, std::nan(""), 1e9, std::numeric_limits<double>::infinity()}) {
    v1::JobSpec spec = MinimalSpec();
    spec.set_max_wall_seconds(bad);
    v1::Job job;
    const grpc::Status s = Create(server, spec, &job);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad;
    EXPECT_NE(s.error_message().find("spec.max_wall_seconds"), std::string::npos) << s.error_message();
    EXPECT_NE(s.error_message().find("[0, 2592000]"), std::string::npos) << s.error_message();
  }
  v1::ListJobsResponse list;
  ASSERT_GRPC_OK(server.List(10, "", "", &list));
  EXPECT_EQ(list.jobs_size(), 0);
}

// ---- the result cache ----------------------------------------------------------------

TEST(ResultCacheKey, CoversTheScenarioAndTheEngineVersionOnly) {
  const v1::Scenario a = MinimalSpec().scenario();
  EXPECT_EQ(ResultCacheKey(a, "0.1.0"), ResultCacheKey(a, "0.1.0"));
  EXPECT_EQ(ResultCacheKey(a, "0.1.0").size(), 64u);
  EXPECT_NE(ResultCacheKey(a, "0.1.0"), ResultCacheKey(a, "0.1.1"));
  v1::Scenario b = a;
  b.set_seed(8);
  EXPECT_NE(ResultCacheKey(a, "0.1.0"), ResultCacheKey(b, "0.1.0"));
  b = a;
  b.mutable_materials(0)->set_mass_max(0.0021);
  EXPECT_NE(ResultCacheKey(a, "0.1.0"), ResultCacheKey(b, "0.1.0"));
}

TEST_F(JobLifecycle, AnIdenticalJobIsServedFromTheCacheOfItsOwnTenantOnly) {
  auto auth_proto = v1::AuthConfig();
  for (const char* name : {"alice", "bob"}) {
    v1::TenantConfig* t = auth_proto.add_tenants();
    t->set_name(name);
    t->add_token_sha256(Sha256Hex(std::string(name) + "-secret"));
  }
  v1::WorkerCredential* w = auth_proto.add_workers();
  w->set_name("w");
  w->set_token_sha256(Sha256Hex("worker-secret"));
  std::unique_ptr<AuthConfig> auth;
  ASSERT_OK(AuthConfig::FromProto(auth_proto, &auth));
  TestServerOptions options;
  options.auth = auth.get();
  TestServer server(options);

  v1::Job first;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &first, "", false, "alice-secret"));
  const Leased l = Lease(server, "worker-secret");
  ASSERT_TRUE(l.leased);
  ASSERT_GRPC_OK(Complete(server, l, "worker-secret"));
  const v1::Job ran = GetJob(server, first.id(), "alice-secret");
  ASSERT_EQ(ran.state(), v1::JOB_STATE_SUCCEEDED);

  // Priority and label do not enter the key.
  v1::JobSpec again = MinimalSpec();
  again.set_label("another label");
  again.set_priority(50);
  v1::Job hit;
  ASSERT_GRPC_OK(Create(server, again, &hit, "", false, "alice-secret"));
  EXPECT_NE(hit.id(), first.id());
  EXPECT_EQ(hit.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(hit.stage(), v1::JOB_STAGE_DONE);
  EXPECT_EQ(hit.cached_from(), first.name());
  EXPECT_EQ(hit.result_file(), ran.result_file());
  EXPECT_EQ(hit.attempts(), 0);
  EXPECT_EQ(hit.spec().label(), "another label");
  grpc::ClientContext ctx;
  WithToken(&ctx, "alice-secret");
  v1::GetResultsRequest req;
  req.set_id(hit.id());
  v1::Results results;
  ASSERT_GRPC_OK(server.sorter().GetResults(&ctx, req, &results));
  EXPECT_EQ(results.adjustment().rows_size(), 1);
  EXPECT_EQ(results.job(), first.name()) << "the file is the source's";

  // Not for another tenant (that would leak alice's results), not with skip_cache, not
  // for another scenario.
  v1::Job bobs;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &bobs, "", false, "bob-secret"));
  EXPECT_EQ(bobs.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(bobs.cached_from(), "");
  v1::Job skipped;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &skipped, "", true, "alice-secret"));
  EXPECT_EQ(skipped.state(), v1::JOB_STATE_QUEUED);
  v1::Job other;
  ASSERT_GRPC_OK(Create(server, SpecNamed("changed"), &other, "", false, "alice-secret"));
  EXPECT_EQ(other.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(Metrics().cache_hits, 1);
  EXPECT_EQ(Metrics().creates_new, 4);
}

// ---- quotas --------------------------------------------------------------------------

class QuotaServer {
 public:
  explicit QuotaServer(int64_t max_queued, int64_t max_running = 0, int64_t max_stored_bytes = 0) {
    v1::AuthConfig proto;
    v1::TenantConfig* t = proto.add_tenants();
    t->set_name("tight");
    t->add_token_sha256(Sha256Hex("tight-secret"));
    t->mutable_quotas()->set_max_queued_jobs(max_queued);
    t->mutable_quotas()->set_max_running_jobs(max_running);
    t->mutable_quotas()->set_max_stored_bytes(max_stored_bytes);
    v1::TenantConfig* free = proto.add_tenants();
    free->set_name("free");
    free->add_token_sha256(Sha256Hex("free-secret"));
    v1::WorkerCredential* w = proto.add_workers();
    w->set_name("w");
    w->set_token_sha256(Sha256Hex("worker-secret"));
    const Status s = AuthConfig::FromProto(proto, &auth_);
    EXPECT_TRUE(s.ok()) << s.ToString();
    TestServerOptions options;
    options.auth = auth_.get();
    options.lease_limits = RunningJobLimits(proto);
    server_ = std::make_unique<TestServer>(options);
  }
  TestServer& server() { return *server_; }

 private:
  std::unique_ptr<AuthConfig> auth_;
  std::unique_ptr<TestServer> server_;
};

TEST_F(JobLifecycle, ARepeatedRequestIdIsAnsweredEvenAtTheQuota) {
  QuotaServer q(1);
  v1::Job first;
  ASSERT_GRPC_OK(Create(q.server(), MinimalSpec(), &first, "req-1", false, "tight-secret"));
  v1::Job refused;
  const grpc::Status s = Create(q.server(), SpecNamed("b"), &refused, "req-2", false, "tight-secret");
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(s.error_message(), "quota max_queued_jobs of tenant tight: limit 1, in use 1, this job needs 1 more");
  // The client retries its first create (say, after a timeout): same job, no refusal.
  v1::Job again;
  ASSERT_GRPC_OK(Create(q.server(), MinimalSpec(), &again, "req-1", false, "tight-secret"));
  EXPECT_EQ(again.id(), first.id());
  EXPECT_EQ(Metrics().creates_repeated, 1);
}

TEST_F(JobLifecycle, ConcurrentCreatesNeverOvershootMaxQueuedJobs) {
  constexpr int kLimit = 5, kThreads = 8, kPerThread = 4;
  QuotaServer q(kLimit);
  std::atomic<int> ok{0}, exhausted{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        v1::Job job;
        const grpc::Status s = Create(q.server(), SpecNamed("race " + std::to_string(t) + "-" + std::to_string(i)),
                                      &job, "", false, "tight-secret");
        if (s.ok()) {
          ++ok;
        } else if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          ++exhausted;
        } else {
          ++other;
          ADD_FAILURE() << s.error_message();
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(ok.load(), kLimit);
  EXPECT_EQ(exhausted.load(), kThreads * kPerThread - kLimit);
  EXPECT_EQ(other.load(), 0);
  grpc::ClientContext ctx;
  WithToken(&ctx, "tight-secret");
  v1::ListJobsRequest req;
  req.set_page_size(1000);
  v1::ListJobsResponse list;
  ASSERT_GRPC_OK(q.server().sorter().ListJobs(&ctx, req, &list));
  EXPECT_EQ(list.jobs_size(), kLimit) << "exactly the quota was queued";
}

TEST_F(JobLifecycle, MaxRunningJobsHoldsQueuedWorkBackAtLeaseTime) {
  QuotaServer q(0, 1);
  v1::Job a, b, c;
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("a"), &a, "", false, "tight-secret"));
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("b"), &b, "", false, "tight-secret"));  // queued, not refused
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("c"), &c, "", false, "free-secret"));
  const Leased first = Lease(q.server(), "worker-secret");
  ASSERT_TRUE(first.leased);
  EXPECT_EQ(first.job.id(), a.id());
  const Leased second = Lease(q.server(), "worker-secret");
  ASSERT_TRUE(second.leased);
  EXPECT_EQ(second.job.id(), c.id()) << "tight is at max_running_jobs = 1: the other tenant's job goes first";
  EXPECT_FALSE(Lease(q.server(), "worker-secret").leased) << "b waits";
  ASSERT_GRPC_OK(Complete(q.server(), first, "worker-secret"));
  const Leased third = Lease(q.server(), "worker-secret");
  ASSERT_TRUE(third.leased);
  EXPECT_EQ(third.job.id(), b.id());
}

// ---- retention -----------------------------------------------------------------------

grpc::Status GetResults(TestServer& server, const std::string& id, const std::string& token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::GetResultsRequest req;
  req.set_id(id);
  v1::Results results;
  return server.sorter().GetResults(&ctx, req, &results);
}

grpc::Status DeleteResults(TestServer& server, const std::string& id, v1::Job* job, const std::string& token = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::DeleteResultsRequest req;
  req.set_id(id);
  return server.sorter().DeleteResults(&ctx, req, job);
}

bool HasResultFile(TestServer& server, const std::string& name) {
  return std::filesystem::exists(server.results_dir() + "/" + name);
}

int64_t MicrosOf(const google::protobuf::Timestamp& t) { return t.seconds() * 1'000'000 + t.nanos() / 1000; }

TEST_F(JobLifecycle, RetentionRemovesResultsOfJobsEndedBeforeTheTtlAndKeepsTheRecord) {
  constexpr int64_t kHour = 3'600'000'000;
  TestServerOptions options;
  options.result_ttl_us = kHour;
  TestServer server(options);
  v1::Job created;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &created));
  const Leased l = Lease(server);
  ASSERT_GRPC_OK(Complete(server, l));
  const v1::Job done = GetJob(server, created.id());
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_TRUE(HasResultFile(server, done.result_file()));
  // A cache hit shares the file: it keeps the file alive until it is as old itself.
  v1::Job hit;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &hit));
  ASSERT_EQ(hit.cached_from(), created.name());
  const int64_t ended = MicrosOf(GetJob(server, hit.id()).end_time());

  EXPECT_EQ(server.retention().RunOnce(ended + kHour - 1), 0) << "younger than the TTL";
  EXPECT_TRUE(HasResultFile(server, done.result_file()));
  EXPECT_GT(server.stored().ResultBytes("local"), 0);

  EXPECT_EQ(server.retention().RunOnce(ended + kHour + 1), 1);
  EXPECT_FALSE(HasResultFile(server, done.result_file()));
  EXPECT_EQ(server.stored().ResultBytes("local"), 0);
  for (const std::string& id : {created.id(), hit.id()}) {
    const v1::Job after = GetJob(server, id);
    EXPECT_EQ(after.state(), v1::JOB_STATE_SUCCEEDED) << "the record stays";
    EXPECT_EQ(MicrosOf(after.results_remove_time()), ended + kHour + 1);
    const grpc::Status s = GetResults(server, id);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(s.error_message().find("were removed at"), std::string::npos) << s.error_message();
  }
  // The cache forgets a removed file: the same scenario runs again.
  v1::Job again;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &again));
  EXPECT_EQ(again.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(again.cached_from(), "");
  EXPECT_EQ(server.retention().RunOnce(ended + 10 * kHour), 0) << "a removed file is not listed again";
}

TEST_F(JobLifecycle, DeleteResultsRemovesAnEndedJobsFilesAndRefusesARunningOne) {
  TestServer server;
  v1::Job created;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &created));
  const Leased l = Lease(server);
  v1::Job job;
  grpc::Status s = DeleteResults(server, created.id(), &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("is JOB_STATE_RUNNING"), std::string::npos) << s.error_message();
  ASSERT_GRPC_OK(Complete(server, l));
  const v1::Job done = GetJob(server, created.id());
  ASSERT_TRUE(HasResultFile(server, done.result_file()));
  ASSERT_GRPC_OK(DeleteResults(server, created.name(), &job));
  EXPECT_TRUE(job.has_results_remove_time());
  EXPECT_FALSE(HasResultFile(server, done.result_file()));
  EXPECT_EQ(GetResults(server, created.id()).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  ASSERT_GRPC_OK(DeleteResults(server, created.id(), &job));  // repeating it is harmless
  EXPECT_EQ(DeleteResults(server, "j0000000000000000", &job).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(JobLifecycle, RemoveUnreferencedDeletesOnlyResultFilesNoStoredJobNames) {
  TestServer server;
  v1::Job created;
  ASSERT_GRPC_OK(Create(server, MinimalSpec(), &created));
  ASSERT_GRPC_OK(Complete(server, Lease(server)));
  const v1::Job done = GetJob(server, created.id());
  // What a crash between a removal's record and its deletion leaves, and files that are
  // not results of ours.
  for (const char* name : {"jdeadbeefdeadbeef-a1.h5", "jdeadbeefdeadbeef-a1.particles.xdmf", "notes.txt"}) {
    std::ofstream(server.results_dir() + "/" + name) << "x";
  }
  EXPECT_EQ(server.retention().RemoveUnreferenced(), 2);
  EXPECT_TRUE(HasResultFile(server, done.result_file()));
  EXPECT_TRUE(HasResultFile(server, "notes.txt"));
  EXPECT_FALSE(HasResultFile(server, "jdeadbeefdeadbeef-a1.h5"));
}

TEST_F(JobLifecycle, MaxStoredBytesRefusesNewJobsOnceTheTenantsResultsFillItAndDeleteResultsFreesIt) {
  // Room for one job's expected output and 1 kB more: the first job is accepted, and once
  // its result file (several kB of HDF5) is held the next one is not.
  scenario::JobCost cost;
  ASSERT_OK(scenario::EstimateJobCost(SpecNamed("b").scenario(), &cost));
  const int64_t limit = cost.output_bytes + 1000;
  QuotaServer q(0, 0, limit);
  v1::Job first;
  ASSERT_GRPC_OK(Create(q.server(), MinimalSpec(), &first, "", false, "tight-secret"));
  ASSERT_GRPC_OK(Complete(q.server(), Lease(q.server(), "worker-secret"), "worker-secret"));
  const int64_t held = q.server().stored().ResultBytes("tight");
  ASSERT_GT(held, 1000);
  v1::Job refused;
  const grpc::Status s = Create(q.server(), SpecNamed("b"), &refused, "", false, "tight-secret");
  ASSERT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_EQ(s.error_message().rfind("quota max_stored_bytes of tenant tight: limit " + MegaBytes(limit) +
                                        " stored, in use " + MegaBytes(held) + " (results " + MegaBytes(held) +
                                        ", assets 0 MB), this job's expected output adds " +
                                        MegaBytes(cost.output_bytes),
                                    0),
            0u)
      << s.error_message();
  EXPECT_NE(s.error_message().find("sorterctl delete-results ID"), std::string::npos);
  v1::Job other;
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("b"), &other, "", false, "free-secret"));  // another tenant is not held
  v1::Job job;
  ASSERT_GRPC_OK(DeleteResults(q.server(), first.id(), &job, "tight-secret"));
  EXPECT_EQ(q.server().stored().ResultBytes("tight"), 0);
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("b"), &refused, "", false, "tight-secret"));
}

// ---- downloads -----------------------------------------------------------------------

struct Download {
  grpc::Status status;
  v1::ResultFileHeader header;
  std::string bytes;
  int chunks = 0;
};

Download GetResultFile(TestServer& server, const std::string& id, const std::string& token, int64_t offset = 0,
                       const std::string& name = "") {
  grpc::ClientContext ctx;
  WithToken(&ctx, token);
  v1::GetResultFileRequest req;
  req.set_id(id);
  req.set_name(name);
  req.set_offset(offset);
  auto reader = server.sorter().GetResultFile(&ctx, req);
  Download d;
  int64_t expected = offset;
  for (v1::ResultFileChunk chunk; reader->Read(&chunk);) {
    if (chunk.has_header()) d.header = chunk.header();
    EXPECT_EQ(chunk.offset(), expected) << "chunks in order, each with its offset";
    expected += static_cast<int64_t>(chunk.data().size());
    d.bytes += chunk.data();
    ++d.chunks;
  }
  d.status = reader->Finish();
  return d;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(JobLifecycle, GetResultFileStreamsTheServersBytesWithTheirChecksumAndResumesAtAnOffset) {
  QuotaServer q(0);
  v1::Job job;
  ASSERT_GRPC_OK(Create(q.server(), MinimalSpec(), &job, "", false, "tight-secret"));
  ASSERT_GRPC_OK(Complete(q.server(), Lease(q.server(), "worker-secret"), "worker-secret"));
  const v1::Job done = GetJob(q.server(), job.id(), "tight-secret");
  const std::string stored = FileBytes(q.server().results_dir() + "/" + done.result_file());
  ASSERT_FALSE(stored.empty());

  const Download whole = GetResultFile(q.server(), job.name(), "tight-secret");
  ASSERT_GRPC_OK(whole.status);
  EXPECT_EQ(whole.bytes, stored);
  EXPECT_EQ(whole.header.name(), done.result_file());
  EXPECT_EQ(whole.header.size(), static_cast<int64_t>(stored.size()));
  EXPECT_EQ(whole.header.sha256(), Sha256Hex(stored));
  const Download rest = GetResultFile(q.server(), job.id(), "tight-secret", 1000);
  ASSERT_GRPC_OK(rest.status);
  EXPECT_EQ(rest.bytes, stored.substr(1000));
  EXPECT_EQ(rest.header.sha256(), whole.header.sha256()) << "the checksum is of the whole file";
  const Download none = GetResultFile(q.server(), job.id(), "tight-secret", static_cast<int64_t>(stored.size()));
  ASSERT_GRPC_OK(none.status);
  EXPECT_EQ(none.bytes, "");
  EXPECT_EQ(none.chunks, 1) << "the header alone";

  EXPECT_EQ(GetResultFile(q.server(), job.id(), "free-secret").status.error_code(), grpc::StatusCode::NOT_FOUND)
      << "another tenant's job is not found";
  EXPECT_EQ(GetResultFile(q.server(), job.id(), "tight-secret", static_cast<int64_t>(stored.size()) + 1)
                .status.error_code(),
            grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(GetResultFile(q.server(), job.id(), "tight-secret", 0, "../jobs.db").status.error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(GetResultFile(q.server(), job.id(), "tight-secret", 0, "other.h5").status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  const std::string stem = done.result_file().substr(0, done.result_file().size() - 3);
  EXPECT_EQ(GetResultFile(q.server(), job.id(), "tight-secret", 0, stem + ".particles.xdmf").status.error_code(),
            grpc::StatusCode::NOT_FOUND)
      << "a companion the run did not write";
  v1::Job queued;
  ASSERT_GRPC_OK(Create(q.server(), SpecNamed("q"), &queued, "", false, "tight-secret"));
  EXPECT_EQ(GetResultFile(q.server(), queued.id(), "tight-secret").status.error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  v1::Job removed;
  ASSERT_GRPC_OK(DeleteResults(q.server(), job.id(), &removed, "tight-secret"));
  const Download gone = GetResultFile(q.server(), job.id(), "tight-secret");
  EXPECT_EQ(gone.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(gone.status.error_message().find("were removed at"), std::string::npos);
}

}  // namespace
}  // namespace sorter::server
