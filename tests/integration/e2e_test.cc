// End to end on loopback: a real sorterd (with real sorter-worker processes), real
// clients. Covers the first slice's "must show" list: idempotent create, watch to
// completion, results equal to a direct engine call, cancel of a running job, paging
// through 50 jobs, bad input refused while the server keeps serving, and sorterctl.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "scenario/run_kinds.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "worker/result_convert.h"
#include "scenario/scenario_convert.h"

namespace sorter::testing {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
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

class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = MakeTempDir("sorter-e2e");
    server_ = new ServerProcess;
    std::string error;
    ASSERT_TRUE(server_->Start(data_, 1, &error)) << error;
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->Stop(), 0) << "sorterd must shut down cleanly on SIGTERM";
    delete server_;
  }
  void SetUp() override {
    channel_ = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
    stub_ = v1::SorterService::NewStub(channel_);
  }

  v1::Job Create(const v1::Scenario& scenario, const std::string& request_id, grpc::Status* status = nullptr) {
    v1::CreateJobRequest req;
    *req.mutable_spec()->mutable_scenario() = scenario;
    req.set_request_id(request_id);
    v1::Job job;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->CreateJob(&ctx, req, &job);
    if (status) *status = s;
    else EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }

  // Watches until a terminal state; returns every update.
  std::vector<v1::Job> WatchToEnd(const std::string& id) {
    v1::WatchJobRequest req;
    req.set_id(id);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    auto reader = stub_->WatchJob(&ctx, req);
    std::vector<v1::Job> updates;
    v1::Job job;
    while (reader->Read(&job)) updates.push_back(job);
    EXPECT_TRUE(reader->Finish().ok());
    return updates;
  }

  static std::string data_;
  static ServerProcess* server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::SorterService::Stub> stub_;
};

std::string EndToEnd::data_;
ServerProcess* EndToEnd::server_ = nullptr;

TEST_F(EndToEnd, IdempotentCreateWatchAndResultsEqualADirectEngineRun) {
  const v1::Scenario scenario = LoadScenario("small_adjustment.json");
  const v1::Job first = Create(scenario, "e2e-idempotent");
  const v1::Job second = Create(scenario, "e2e-idempotent");
  EXPECT_EQ(first.id(), second.id()) << "one request_id, one job";

  const std::vector<v1::Job> updates = WatchToEnd(first.id());
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), v1::JOB_STATE_SUCCEEDED) << updates.back().error().message();
  EXPECT_EQ(updates.back().attempts(), 1);

  v1::GetResultsRequest req;
  req.set_id(first.id());
  v1::Results results;
  grpc::ClientContext ctx;
  ASSERT_TRUE(stub_->GetResults(&ctx, req, &results).ok());
  ASSERT_EQ(results.adjustment().rows_size(), 4);
  EXPECT_FALSE(results.result_path().empty());
  EXPECT_TRUE(std::ifstream(results.result_path()).good()) << results.result_path();

  engine::AdjustmentStudyConfig config;
  std::string error;
  ASSERT_TRUE(scenario::ToAdjustmentStudyConfig(scenario, &config, &error));
  engine::AdjustmentStudyResult direct;
  ASSERT_TRUE(engine::RunAdjustmentStudy(config, engine::NullObserver(), &direct).ok());
  for (int i = 0; i < 4; ++i) {
    const engine::AdjustmentRow served = worker::FromAdjustmentRow(results.adjustment().rows(i));
    const engine::AdjustmentRow& d = direct.rows[static_cast<size_t>(i)];
    EXPECT_EQ(served.material, d.material);
    EXPECT_EQ(served.belt_velocity, d.belt_velocity);
    EXPECT_EQ(served.d_alpha_deg, d.d_alpha_deg);
    EXPECT_EQ(served.d_beta_deg, d.d_beta_deg);
    EXPECT_EQ(served.d_x_c, d.d_x_c);
    EXPECT_EQ(served.d_x_n, d.d_x_n);
    EXPECT_EQ(served.activation_duration, d.activation_duration);
    EXPECT_EQ(served.activation_offset, d.activation_offset);
    EXPECT_EQ(served.activation_x, d.activation_x);
  }
}

TEST_F(EndToEnd, CancellingARunningJobStopsItWithinASecond) {
  v1::Scenario scenario = LoadScenario("seed_adjustment.json");
  const v1::Job job = Create(scenario, "e2e-cancel");
  // Wait until the worker reports progress.
  const auto until = Clock::now() + std::chrono::seconds(60);
  v1::Job now;
  while (Clock::now() < until) {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_id(job.id());
    ASSERT_TRUE(stub_->GetJob(&ctx, req, &now).ok());
    if (now.state() == v1::JOB_STATE_RUNNING && now.progress().fraction() > 0.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(now.state(), v1::JOB_STATE_RUNNING);
  EXPECT_FALSE(now.progress().detail().empty());

  const auto asked = Clock::now();
  v1::CancelJobRequest cancel;
  cancel.set_id(job.id());
  v1::Job after;
  grpc::ClientContext ctx;
  ASSERT_TRUE(stub_->CancelJob(&ctx, cancel, &after).ok());
  const std::vector<v1::Job> updates = WatchToEnd(job.id());
  const double seconds = std::chrono::duration<double>(Clock::now() - asked).count();
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), v1::JOB_STATE_CANCELLED);
  EXPECT_LT(seconds, 1.5) << "cancel took " << seconds << " s";
}

TEST_F(EndToEnd, BadInputIsRefusedNamingTheFieldAndTheServerKeepsServing) {
  v1::Scenario bad = LoadScenario("small_adjustment.json");
  bad.mutable_adjustment()->set_belt_velocities(0, -1.0);
  grpc::Status status;
  Create(bad, "e2e-bad", &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("belt_velocities"), std::string::npos) << status.error_message();

  grpc::health::v1::HealthCheckRequest hreq;
  grpc::health::v1::HealthCheckResponse hres;
  grpc::ClientContext hctx;
  ASSERT_TRUE(grpc::health::v1::Health::NewStub(channel_)->Check(&hctx, hreq, &hres).ok());
  EXPECT_EQ(hres.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(EndToEnd, SorterctlSubmitsWatchesAndPrintsTheTable) {
  std::string out;
  const int code = RunCommand({SORTERCTL_PATH, "--server", server_->address(), "submit",
                               std::string(SORTER_SCENARIO_DIR) + "/small_adjustment.json", "--results"},
                              &out);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("SUCCEEDED"), std::string::npos) << out;
  EXPECT_NE(out.find("HDF5:"), std::string::npos) << out;
  EXPECT_NE(out.find("sand_lime_brick"), std::string::npos) << out;
  EXPECT_NE(out.find("rk4"), std::string::npos) << "work-precision table missing:\n" << out;

  const std::string bad_file = data_ + "/bad.json";
  std::ofstream(bad_file) << R"({"materials": [], "adjustment": {}})";
  const int bad = RunCommand({SORTERCTL_PATH, "--server", server_->address(), "submit", bad_file}, &out);
  EXPECT_EQ(bad, 2) << out;
  EXPECT_NE(out.find("materials"), std::string::npos) << out;
}

// sorterctl download: the job's result file equals the server's bytes; a part left by an
// interrupted download is resumed; a part that is not the file's beginning fails the
// checksum and is removed.
TEST_F(EndToEnd, SorterctlDownloadsTheResultFileChecksumCheckedAndResumes) {
  v1::Scenario s = LoadScenario("small_adjustment.json");
  s.set_seed(4242);  // its own run, not a cache hit
  const v1::Job job = Create(s, "e2e-download");
  ASSERT_EQ(WatchToEnd(job.id()).back().state(), v1::JOB_STATE_SUCCEEDED);
  v1::Job done;
  {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_id(job.id());
    ASSERT_TRUE(stub_->GetJob(&ctx, req, &done).ok());
  }
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string server_bytes = read(data_ + "/results/" + done.result_file());
  ASSERT_FALSE(server_bytes.empty());
  const std::string out_dir = data_ + "/downloads";
  const std::string file = out_dir + "/" + done.result_file();
  std::string out;
  const std::vector<std::string> download = {SORTERCTL_PATH, "--server", server_->address(), "download", job.id(),
                                             "--out", out_dir};
  ASSERT_EQ(RunCommand(download, &out), 0) << out;
  EXPECT_NE(out.find("sha256 "), std::string::npos) << out;
  EXPECT_EQ(read(file), server_bytes);

  std::filesystem::remove(file);
  std::ofstream(file + ".part", std::ios::binary) << server_bytes.substr(0, 2000);
  ASSERT_EQ(RunCommand(download, &out), 0) << out;
  EXPECT_EQ(read(file), server_bytes);
  EXPECT_FALSE(std::filesystem::exists(file + ".part"));

  std::filesystem::remove(file);
  std::ofstream(file + ".part", std::ios::binary) << std::string(2000, 'x');
  EXPECT_EQ(RunCommand(download, &out), 1) << out;
  EXPECT_NE(out.find("are not the server's"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(file + ".part"));
  EXPECT_FALSE(std::filesystem::exists(file));
}

TEST(EndToEndQueue, ListPagesThroughFiftyJobs) {
  // No workers: the jobs stay queued while we page.
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(MakeTempDir("sorter-e2e-list"), 0, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  std::set<std::string> created;
  const v1::Scenario scenario = LoadScenario("small_adjustment.json");
  for (int i = 0; i < 50; ++i) {
    v1::CreateJobRequest req;
    *req.mutable_spec()->mutable_scenario() = scenario;
    req.set_request_id("list-" + std::to_string(i));
    v1::Job job;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->CreateJob(&ctx, req, &job).ok());
    created.insert(job.id());
  }
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    v1::ListJobsRequest req;
    req.set_page_size(7);
    req.set_page_token(token);
    v1::ListJobsResponse res;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->ListJobs(&ctx, req, &res).ok());
    for (const auto& j : res.jobs()) seen.push_back(j.id());
    token = res.next_page_token();
    ++pages;
  } while (!token.empty() && pages < 20);
  EXPECT_EQ(pages, 8);
  EXPECT_EQ(seen.size(), 50u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()), created);
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
}  // namespace sorter::testing
