// Authentication, tenants and quotas end to end (DESIGN.md §6, server/tenant.h): a real
// sorterd with --auth-config on loopback, one local worker (which gets its worker token
// from sorterd), real gRPC and HTTP clients. Covers: no or a bad token is UNAUTHENTICATED
// on every service; tenant B sees nothing of tenant A's job on any RPC (NOT_FOUND, or an
// empty list); quotas refuse with RESOURCE_EXHAUSTED naming quota, limit and use;
// WorkerService needs a worker token; HTTP gives 401 and 404; an oversized request is
// refused by the transport.
#include <arpa/inet.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include "server_process.h"
#include "tests/common/scenario_json.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "sorter/v1/worker_service.grpc.pb.h"

namespace sorter::testing {
namespace {

v1::Scenario LoadScenario(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/" + name);
}

std::string HashToken(const std::string& token) { return HashTokenWithSorterd(SORTERD_PATH, token); }

// A port that was free a moment ago (for --http-port, whose line ServerProcess skips).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

void WithToken(grpc::ClientContext* ctx, const std::string& token) {
  if (!token.empty()) ctx->AddMetadata("authorization", "Bearer " + token);
}

class AuthEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = MakeTempDir("sorter-e2e-auth");
    const std::string config = data_ + "/auth.json";
    std::ofstream(config) << R"({
  "tenants": [
    {"name": "alice", "tokenSha256": [")" << HashToken("alice-secret") << R"("]},
    {"name": "bob", "tokenSha256": [")" << HashToken("bob-secret") << R"("]},
    {"name": "tight", "tokenSha256": [")" << HashToken("tight-secret") << R"("],
     "quotas": {"maxSimulatedTime": 1.0, "maxQueuedJobs": 1}}
  ],
  "workers": [{"name": "remote", "tokenSha256": ")" << HashToken("worker-secret") << R"("}]
})";
    http_port_ = FreePort();
    server_ = new ServerProcess;
    server_->set_extra_args({"--auth-config", config, "--http-port", std::to_string(http_port_),
                             "--max-request-bytes", std::to_string(1 << 20)});
    std::string error;
    ASSERT_TRUE(server_->Start(data_ + "/data", 1, &error)) << error;
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->Stop(), 0) << "sorterd must shut down cleanly on SIGTERM";
    delete server_;
  }
  void SetUp() override {
    channel_ = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
    stub_ = v1::SorterService::NewStub(channel_);
    worker_stub_ = v1::WorkerService::NewStub(channel_);
  }

  grpc::Status Create(const std::string& token, const v1::Scenario& scenario, v1::Job* job,
                      const std::string& label = "") {
    v1::CreateJobRequest req;
    *req.mutable_spec()->mutable_scenario() = scenario;
    req.mutable_spec()->set_label(label);
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->CreateJob(&ctx, req, job);
  }
  grpc::Status Get(const std::string& token, const std::string& id, v1::Job* job) {
    v1::GetJobRequest req;
    req.set_id(id);
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->GetJob(&ctx, req, job);
  }
  grpc::Status List(const std::string& token, const std::string& parent, v1::ListJobsResponse* resp) {
    v1::ListJobsRequest req;
    req.set_parent(parent);
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->ListJobs(&ctx, req, resp);
  }
  grpc::Status Cancel(const std::string& token, const std::string& id) {
    v1::CancelJobRequest req;
    req.set_id(id);
    v1::Job job;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->CancelJob(&ctx, req, &job);
  }
  grpc::Status Retry(const std::string& token, const std::string& id) {
    v1::RetryJobRequest req;
    req.set_id(id);
    v1::Job job;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->RetryJob(&ctx, req, &job);
  }
  grpc::Status Results(const std::string& token, const std::string& id) {
    v1::GetResultsRequest req;
    req.set_id(id);
    v1::Results results;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->GetResults(&ctx, req, &results);
  }
  grpc::Status Activations(const std::string& token, const std::string& id) {
    v1::ListActivationsRequest req;
    req.set_job(id);
    v1::ListActivationsResponse resp;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->ListActivations(&ctx, req, &resp);
  }
  // Every update until the stream ends; the stream's status in *status.
  std::vector<v1::Job> Watch(const std::string& token, const std::string& id, grpc::Status* status) {
    v1::WatchJobRequest req;
    req.set_id(id);
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto reader = stub_->WatchJob(&ctx, req);
    std::vector<v1::Job> updates;
    v1::Job job;
    while (reader->Read(&job)) updates.push_back(job);
    *status = reader->Finish();
    return updates;
  }
  grpc::Status Capabilities(const std::string& token) {
    v1::Capabilities caps;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    return stub_->GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps);
  }
  // A lease that can match no job (an unknown run kind): tests auth without taking work.
  grpc::Status LeaseNothing(const std::string& token) {
    v1::LeaseJobRequest req;
    req.set_worker_id("auth-test");
    req.add_run_kinds("no-such-kind");
    v1::LeaseJobResponse resp;
    grpc::ClientContext ctx;
    WithToken(&ctx, token);
    const grpc::Status s = worker_stub_->LeaseJob(&ctx, req, &resp);
    EXPECT_FALSE(resp.has_job());
    return s;
  }

  static std::string data_;
  static int http_port_;
  static ServerProcess* server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::SorterService::Stub> stub_;
  std::unique_ptr<v1::WorkerService::Stub> worker_stub_;
};

std::string AuthEndToEnd::data_;
int AuthEndToEnd::http_port_ = 0;
ServerProcess* AuthEndToEnd::server_ = nullptr;

TEST_F(AuthEndToEnd, NoTokenOrABadTokenIsUnauthenticatedWithoutNamingTenants) {
  for (const std::string token : {"", "not-a-token", "alice-secretX"}) {
    SCOPED_TRACE("token \"" + token + "\"");
    v1::Job job;
    grpc::Status s = Create(token, LoadScenario("small_adjustment.json"), &job);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED) << s.error_message();
    EXPECT_EQ(s.error_message().find("alice"), std::string::npos) << s.error_message();
    v1::ListJobsResponse list;
    EXPECT_EQ(List(token, "", &list).error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(Get(token, "j0000000000000001", &job).error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(Capabilities(token).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  v1::Job job;
  const grpc::Status none = Create("", LoadScenario("small_adjustment.json"), &job);
  EXPECT_NE(none.error_message().find("Bearer"), std::string::npos) << "says what to send: " << none.error_message();
  EXPECT_TRUE(Capabilities("bob-secret").ok());
}

TEST_F(AuthEndToEnd, ATenantSeesNothingOfAnotherTenantsJobOnAnyRpc) {
  v1::Job job;
  ASSERT_TRUE(Create("alice-secret", LoadScenario("small_adjustment.json"), &job, "alice's").ok());
  const std::string id = job.id();

  v1::Job seen;
  EXPECT_EQ(Get("bob-secret", id, &seen).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Cancel("bob-secret", id).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Results("bob-secret", id).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Activations("bob-secret", id).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Retry("bob-secret", id).error_code(), grpc::StatusCode::NOT_FOUND);
  grpc::Status watch;
  EXPECT_TRUE(Watch("bob-secret", id, &watch).empty());
  EXPECT_EQ(watch.error_code(), grpc::StatusCode::NOT_FOUND);
  v1::ListJobsResponse list;
  ASSERT_TRUE(List("bob-secret", "", &list).ok());
  for (const v1::Job& j : list.jobs()) EXPECT_NE(j.id(), id) << "bob's list holds alice's job";
  EXPECT_EQ(List("bob-secret", id, &list).error_code(), grpc::StatusCode::NOT_FOUND) << "as a sweep parent";

  // Alice's job runs on the local worker, which authenticated with sorterd's own worker
  // token, and is whole and hers after bob's cancel attempt.
  const std::vector<v1::Job> updates = Watch("alice-secret", id, &watch);
  ASSERT_TRUE(watch.ok()) << watch.error_message();
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), v1::JOB_STATE_SUCCEEDED) << updates.back().error().message();
  EXPECT_TRUE(Results("alice-secret", id).ok());
  ASSERT_TRUE(List("alice-secret", "", &list).ok());
  bool listed = false;
  for (const v1::Job& j : list.jobs()) listed = listed || j.id() == id;
  EXPECT_TRUE(listed);
}

TEST_F(AuthEndToEnd, QuotasRefuseWithTheQuotaItsLimitAndTheUse) {
  v1::Job job;
  // small_sorting simulates 1.2 s; tight may simulate 1 s per job.
  grpc::Status s = Create("tight-secret", LoadScenario("small_sorting.json"), &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("quota max_simulated_time of tenant tight: limit 1 s"), std::string::npos)
      << s.error_message();
  EXPECT_NE(s.error_message().find("1.2 s"), std::string::npos) << s.error_message();
  // small_sweep's 4 points of 0.8 s are one job of 3.2 s: the whole job counts.
  v1::Scenario sweep = LoadScenario("small_sweep.json");
  s = Create("tight-secret", sweep, &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("quota max_simulated_time of tenant tight: limit 1 s simulated, this job's "
                                   "estimate is 3.2 s simulated"),
            std::string::npos)
      << s.error_message();
  // Points of 0.2 s fit the time quota (0.8 s), but queue 4 jobs at once; tight may queue 1.
  sweep.mutable_sweep()->mutable_base()->set_duration(0.2);
  sweep.mutable_sweep()->mutable_base()->set_warmup(0.1);
  s = Create("tight-secret", sweep, &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("quota max_queued_jobs of tenant tight: limit 1, in use 0"), std::string::npos)
      << s.error_message();
  v1::ListJobsResponse list;
  ASSERT_TRUE(List("tight-secret", "", &list).ok());
  EXPECT_EQ(list.jobs_size(), 0) << "a refused job queues nothing";
}

TEST_F(AuthEndToEnd, WorkerServiceNeedsAWorkerToken) {
  EXPECT_EQ(LeaseNothing("").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(LeaseNothing("bad").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(LeaseNothing("alice-secret").error_code(), grpc::StatusCode::UNAUTHENTICATED)
      << "a tenant token is no worker token";
  const grpc::Status ok = LeaseNothing("worker-secret");
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  // The other WorkerService calls too (checked before their fields).
  v1::FailJobRequest fail;
  v1::FailJobResponse fail_resp;
  grpc::ClientContext ctx;
  WithToken(&ctx, "bob-secret");
  EXPECT_EQ(worker_stub_->FailJob(&ctx, fail, &fail_resp).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(AuthEndToEnd, HttpGives401WithoutAToken404ForAnotherTenantsJob) {
  v1::Job job;
  ASSERT_TRUE(Create("alice-secret", LoadScenario("small_adjustment.json"), &job).ok());
  httplib::Client http("127.0.0.1", http_port_);
  auto r = http.Get("/api/v1/jobs/" + job.id());
  ASSERT_TRUE(r) << "HTTP on port " << http_port_;
  EXPECT_EQ(r->status, 401) << r->body;
  EXPECT_NE(r->body.find("UNAUTHENTICATED"), std::string::npos) << r->body;
  EXPECT_EQ(r->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u);
  r = http.Get("/api/v1/jobs/" + job.id(), {{"Authorization", "Bearer wrong"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401) << r->body;
  r = http.Get("/api/v1/jobs/" + job.id(), {{"Authorization", "Bearer bob-secret"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404) << r->body;
  r = http.Get("/api/v1/jobs/" + job.id(), {{"Authorization", "Bearer alice-secret"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_NE(r->body.find(job.id()), std::string::npos);
}

TEST_F(AuthEndToEnd, ARequestAboveTheSizeLimitIsResourceExhausted) {
  v1::Job job;
  const grpc::Status s =
      Create("alice-secret", LoadScenario("small_adjustment.json"), &job, std::string(2 << 20, 'x'));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
}

TEST_F(AuthEndToEnd, SorterctlSendsItsTokenFromTheEnvironmentOrTheFlag) {
  std::string out;
  EXPECT_NE(RunCommand({SORTERCTL_PATH, "--server", server_->address(), "capabilities"}, &out), 0) << out;
  EXPECT_NE(out.find("UNAUTHENTICATED"), std::string::npos) << out;
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server_->address(), "--token", "bob-secret", "capabilities"}, &out), 0)
      << out;
  EXPECT_EQ(RunCommand({"/usr/bin/env", "SORTER_TOKEN=bob-secret", SORTERCTL_PATH, "--server", server_->address(),
                        "list"},
                       &out),
            0)
      << out;
}

}  // namespace
}  // namespace sorter::testing
