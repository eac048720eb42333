// Fault: a worker frozen (SIGSTOP) past its lease (docs/load-and-faults.md). sorterd runs
// with no local workers and a 1 s lease; worker A (a real sorter-worker process) leases a
// job that runs several seconds and is stopped mid-run. Once its lease lapsed, worker B
// leases the job again and runs it to the end. A is then continued (SIGCONT): its
// heartbeat (or its CompleteJob, should its run finish first) presents the old lease token
// and is refused with FAILED_PRECONDITION, which it reports in its log ("lease ... lost" or
// "no longer held"), and the job keeps B's outcome: SUCCEEDED, attempts == 2, the result
// file of attempt 2, intact and readable.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>

#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {
namespace {

using Clock = std::chrono::steady_clock;

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok());
  return s;
}

v1::Job GetJob(v1::SorterService::Stub* stub, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  grpc::ClientContext ctx;
  v1::Job job;
  const grpc::Status s = stub->GetJob(&ctx, req, &job);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return job;
}

// Polls GetJob until `done` holds or `seconds` pass; returns the last job read.
template <typename Pred>
v1::Job WaitFor(v1::SorterService::Stub* stub, const std::string& id, double seconds, Pred done) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  v1::Job job = GetJob(stub, id);
  while (!done(job) && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    job = GetJob(stub, id);
  }
  return job;
}

std::vector<std::string> WorkerArgs(const std::string& address, const std::string& id, const std::string& scratch) {
  return {SORTER_WORKER_PATH, "--server", address, "--worker-id", id, "--threads", "1", "--scratch", scratch};
}

TEST(LeaseFencing, AWorkerStoppedPastItsLeaseCannotOverwriteTheJobOfItsSuccessor) {
  const std::string data = MakeTempDir("sorter-fencing");
  ASSERT_FALSE(data.empty());
  ServerProcess server;
  server.set_lease_seconds(1);
  std::string error;
  ASSERT_TRUE(server.Start(data, 0, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  // small_sorting runs several seconds on one thread. A seed of its own keeps it from being
  // served by a result cache.
  v1::CreateJobRequest create;
  *create.mutable_spec()->mutable_scenario() = LoadScenario("small_sorting.json");
  create.mutable_spec()->mutable_scenario()->set_seed(4242);
  create.set_request_id("fencing-job");
  v1::Job job;
  {
    grpc::ClientContext ctx;
    const grpc::Status s = stub->CreateJob(&ctx, create, &job);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }

  ChildProcess a;
  ASSERT_TRUE(a.Start(WorkerArgs(server.address(), "worker-a", data + "/scratch-a"), data + "/worker-a.log", &error))
      << error;
  // A is simulating: leased, and its heartbeats have reported progress.
  v1::Job running = WaitFor(stub.get(), job.id(), 60, [](const v1::Job& j) {
    return j.state() == v1::JOB_STATE_RUNNING && j.stage() == v1::JOB_STAGE_SIMULATING && j.progress().fraction() > 0;
  });
  ASSERT_EQ(running.state(), v1::JOB_STATE_RUNNING) << a.ReadLog();
  ASSERT_EQ(running.attempts(), 1);
  ASSERT_LT(running.progress().fraction(), 0.8) << "the job ran too fast to stop it mid-run";
  a.Signal(SIGSTOP);

  // Past the lease (1 s) and a reaper period (0.5 s): the job is no longer A's.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const v1::Job lapsed = GetJob(stub.get(), job.id());
  EXPECT_NE(lapsed.state(), v1::JOB_STATE_SUCCEEDED) << "A was stopped: nobody could finish the job";

  ChildProcess b;
  ASSERT_TRUE(b.Start(WorkerArgs(server.address(), "worker-b", data + "/scratch-b"), data + "/worker-b.log", &error))
      << error;
  // B leases it (a retry may wait for a backoff first).
  const v1::Job second = WaitFor(stub.get(), job.id(), 90, [](const v1::Job& j) {
    return j.attempts() >= 2 && j.state() == v1::JOB_STATE_RUNNING;
  });
  ASSERT_EQ(second.attempts(), 2) << b.ReadLog();
  ASSERT_EQ(second.state(), v1::JOB_STATE_RUNNING);

  // A wakes up while B holds the lease: its next call presents the stale token.
  a.Signal(SIGCONT);
  const auto until = Clock::now() + std::chrono::seconds(60);
  std::string a_log;
  // The heartbeat refused: "lease_lost job=<id>" (plain "lease of <id> lost" in older
  // logs); a CompleteJob refused: "... lease on job <id> is no longer held ...".
  const auto refused = [&](const std::string& log) {
    return log.find("lease_lost job=" + job.id()) != std::string::npos ||
           log.find("lease of " + job.id() + " lost") != std::string::npos ||
           log.find("lease on job " + job.id() + " is no longer held") != std::string::npos;
  };
  while (Clock::now() < until) {
    a_log = a.ReadLog();
    if (refused(a_log)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(refused(a_log)) << "worker A's log does not show its lease refused:\n" << a_log;

  const v1::Job done = WaitFor(stub.get(), job.id(), 120, [](const v1::Job& j) {
    return j.state() != v1::JOB_STATE_QUEUED && j.state() != v1::JOB_STATE_RUNNING;
  });
  a.Signal(SIGTERM);
  b.Signal(SIGTERM);
  EXPECT_EQ(a.Wait(30), 0);
  EXPECT_EQ(b.Wait(30), 0);

  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().message() << "\nB:\n" << b.ReadLog();
  EXPECT_EQ(done.attempts(), 2);
  EXPECT_EQ(done.result_file(), job.id() + "-a2.h5") << "the result must be B's (attempt 2)";
  // A's late calls changed nothing: still B's outcome a moment later.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const v1::Job later = GetJob(stub.get(), job.id());
  EXPECT_EQ(later.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(later.attempts(), 2);
  EXPECT_EQ(later.result_file(), done.result_file());

  v1::GetResultsRequest get;
  get.set_id(job.id());
  v1::Results results;
  grpc::ClientContext ctx;
  const grpc::Status s = stub->GetResults(&ctx, get, &results);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(results.job(), "jobs/" + job.id());
  EXPECT_TRUE(results.has_sorting());
  EXPECT_TRUE(std::filesystem::exists(data + "/results/" + job.id() + "-a2.h5"));
  EXPECT_FALSE(std::filesystem::exists(data + "/results/" + job.id() + "-a1.h5")) << "A's result must not be kept";
  for (const auto& entry : std::filesystem::directory_iterator(data + "/results")) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left over: " << entry.path();
  }
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
}  // namespace sorter::testing
