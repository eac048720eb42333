// The sweep run kind end to end: a real sorterd with real sorter-worker processes runs
// scenarios/small_sweep.json (2 × 2 points of a tiny DEM sorting run), sorterctl submits
// it, follows it and prints its table; a cancelled sweep leaves no child live; and a sweep
// whose last point ended without being aggregated (a crash between the child's end and
// the parent's table) is finished when sorterd starts again.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "storage/job_store.h"
#include "tests/common/scenario_json.h"

namespace sorter::testing {
namespace {

using Clock = std::chrono::steady_clock;

const std::string kSmallSweep = std::string(SORTER_SCENARIO_DIR) + "/small_sweep.json";

v1::Scenario LoadScenario(const std::string& path) { return test_util::LoadScenarioJson(path); }

class Client {
 public:
  explicit Client(const std::string& address)
      : stub_(v1::SorterService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()))) {}

  v1::Job Create(const v1::Scenario& scenario) {
    v1::CreateJobRequest req;
    *req.mutable_spec()->mutable_scenario() = scenario;
    v1::Job job;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->CreateJob(&ctx, req, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }
  v1::Job Get(const std::string& id) {
    v1::GetJobRequest req;
    req.set_id(id);
    v1::Job job;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->GetJob(&ctx, req, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }
  std::vector<v1::Job> Children(const std::string& parent) {
    v1::ListJobsRequest req;
    req.set_parent(parent);
    req.set_page_size(1000);
    v1::ListJobsResponse resp;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->ListJobs(&ctx, req, &resp);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return {resp.jobs().begin(), resp.jobs().end()};
  }
  v1::Job Cancel(const std::string& id) {
    v1::CancelJobRequest req;
    req.set_id(id);
    v1::Job job;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->CancelJob(&ctx, req, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }
  grpc::Status Results(const std::string& id, v1::Results* out) {
    v1::GetResultsRequest req;
    req.set_id(id);
    grpc::ClientContext ctx;
    return stub_->GetResults(&ctx, req, out);
  }
  // Polls until the job is terminal or the timeout passes.
  v1::Job WaitTerminal(const std::string& id, std::chrono::seconds timeout) {
    const auto until = Clock::now() + timeout;
    v1::Job job = Get(id);
    while (!IsTerminal(job) && Clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      job = Get(id);
    }
    return job;
  }
  static bool IsTerminal(const v1::Job& j) {
    return j.state() == v1::JOB_STATE_SUCCEEDED || j.state() == v1::JOB_STATE_FAILED ||
           j.state() == v1::JOB_STATE_CANCELLED;
  }

 private:
  std::unique_ptr<v1::SorterService::Stub> stub_;
};

std::string JobIdFromSubmitOutput(const std::string& out) {
  const size_t at = out.find("job ");
  if (at == std::string::npos) return "";
  const size_t end = out.find(' ', at + 4);
  return out.substr(at + 4, end - at - 4);
}

TEST(EndToEndSweep, SubmitRunsEveryPointAndPrintsTheTable) {
  const std::string data = MakeTempDir("sorter-e2e-sweep");
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 2, &error)) << error;

  std::string out;
  const int code =
      RunCommand({SORTERCTL_PATH, "--server", server.address(), "submit", kSmallSweep, "--results"}, &out);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("JOB_STATE_SUCCEEDED"), std::string::npos) << out;
  EXPECT_NE(out.find("sweep (4 points, 4 succeeded)"), std::string::npos) << out;
  EXPECT_NE(out.find("/4 points done"), std::string::npos) << "the parent's bar follows its points:\n" << out;
  const std::string id = JobIdFromSubmitOutput(out);
  ASSERT_FALSE(id.empty()) << out;

  Client client(server.address());
  const v1::Job parent = client.Get(id);
  EXPECT_EQ(parent.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(parent.run_kind(), "sweep");
  const std::vector<v1::Job> children = client.Children(id);
  ASSERT_EQ(children.size(), 4u);
  v1::Results results;
  ASSERT_TRUE(client.Results(id, &results).ok());
  ASSERT_EQ(results.sweep().rows_size(), 4);
  for (int i = 0; i < 4; ++i) {
    const v1::Job& child = children[static_cast<size_t>(i)];
    const v1::SweepRow& row = results.sweep().rows(i);
    EXPECT_EQ(child.state(), v1::JOB_STATE_SUCCEEDED) << child.error().message();
    EXPECT_EQ(child.point_index(), i);
    EXPECT_EQ(row.child_job(), child.name());
    EXPECT_EQ(row.state(), "SUCCEEDED");
    EXPECT_EQ(row.belt_velocity(), i < 2 ? 1.1 : 1.5);
    EXPECT_EQ(row.valve_mode(), i % 2 == 0 ? "instantaneous" : "lagged");
    // Rates are fractions with their Wilson interval around them.
    EXPECT_TRUE(row.tnr_lo() <= row.tnr() && row.tnr() <= row.tnr_hi()) << i;
    EXPECT_TRUE(row.tpr_lo() <= row.tpr() && row.tpr() <= row.tpr_hi()) << i;
    EXPECT_GT(row.wall_time_seconds(), 0.0);
    EXPECT_GT(row.measured_particle_velocity(), 0.0);
    // The row's numbers are the child's own headline numbers.
    v1::Results own;
    ASSERT_TRUE(client.Results(child.id(), &own).ok());
    ASSERT_GT(own.sorting().summary_size(), 0);
    EXPECT_EQ(row.activations(), own.sorting().summary(0).activations());
    EXPECT_EQ(row.wall_time_seconds(), own.sorting().summary(0).wall_time_seconds());
  }

  const int listed = RunCommand({SORTERCTL_PATH, "--server", server.address(), "list", "--parent", id}, &out);
  EXPECT_EQ(listed, 0) << out;
  for (const v1::Job& child : children) EXPECT_NE(out.find(child.id()), std::string::npos) << out;
  EXPECT_EQ(out.find(id + " "), std::string::npos) << "the parent itself is not among its children:\n" << out;

  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", id, "--format", "csv"}, &out), 0);
  EXPECT_EQ(out.rfind("child_job,belt_velocity,mass_flow,mixture,model,valve_mode,state,tnr,", 0), 0u) << out;
  EXPECT_EQ(server.Stop(), 0);
}

TEST(EndToEndSweep, CancelLeavesNoChildQueuedOrRunning) {
  const std::string data = MakeTempDir("sorter-e2e-sweep-cancel");
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 1, &error)) << error;
  Client client(server.address());
  const v1::Job parent = client.Create(LoadScenario(kSmallSweep));
  // Wait for the first point to run, then cancel the sweep.
  const auto until = Clock::now() + std::chrono::seconds(30);
  while (client.Get(parent.id()).state() != v1::JOB_STATE_RUNNING && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const v1::Job cancelled = client.Cancel(parent.id());
  EXPECT_TRUE(cancelled.cancel_requested());
  const v1::Job end = client.WaitTerminal(parent.id(), std::chrono::seconds(30));
  EXPECT_EQ(end.state(), v1::JOB_STATE_CANCELLED);
  for (const v1::Job& child : client.Children(parent.id())) {
    EXPECT_TRUE(Client::IsTerminal(child)) << "point " << child.point_index() << " is "
                                           << v1::JobState_Name(child.state());
  }
  v1::Results results;
  ASSERT_TRUE(client.Results(parent.id(), &results).ok()) << "a cancelled sweep keeps its table";
  EXPECT_EQ(results.sweep().rows_size(), 4);
  EXPECT_EQ(server.Stop(), 0);
}

TEST(EndToEndSweep, ARestartFinishesASweepWhoseLastPointEndedUnaggregated) {
  const std::string data = MakeTempDir("sorter-e2e-sweep-restart");
  std::string parent_id;
  {
    ServerProcess server;  // no workers: the points stay queued
    std::string error;
    ASSERT_TRUE(server.Start(data, 0, &error)) << error;
    Client client(server.address());
    parent_id = client.Create(LoadScenario(kSmallSweep)).id();
    ASSERT_EQ(server.Stop(), 0);
  }
  {
    // While sorterd is down, every point ends through the store alone, as if the server
    // had died right after committing each child's end and before aggregating.
    std::unique_ptr<storage::JobStore> store;
    ASSERT_TRUE(storage::OpenSqliteJobStore(data + "/jobs.db", &store).ok());
    for (int i = 0; i < 4; ++i) {
      std::optional<storage::JobRecord> child;
      ASSERT_TRUE(store->LeaseNext("crashed-worker", 60'000'000, 1, &child).ok());
      ASSERT_TRUE(child.has_value());
      ASSERT_TRUE(store->Fail(child->id, child->lease_token, 3, "lost with the server", 2).ok());
    }
    storage::JobRecord parent;
    ASSERT_TRUE(store->GetById(parent_id, &parent).ok());
    ASSERT_EQ(parent.state, storage::JobState::kRunning);
  }
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 0, &error)) << error;
  Client client(server.address());
  const v1::Job parent = client.Get(parent_id);
  EXPECT_EQ(parent.state(), v1::JOB_STATE_FAILED) << "finished before the server answered its first call";
  EXPECT_NE(parent.error().message().find("4 of 4 points did not succeed"), std::string::npos)
      << parent.error().message();
  v1::Results results;
  ASSERT_TRUE(client.Results(parent_id, &results).ok());
  ASSERT_EQ(results.sweep().rows_size(), 4);
  for (const v1::SweepRow& row : results.sweep().rows()) {
    EXPECT_EQ(row.state(), "FAILED");
    EXPECT_TRUE(std::isnan(row.tnr()));
  }
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
}  // namespace sorter::testing
