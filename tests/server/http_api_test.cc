// The HTTP/JSON API (server/http_api.h) against the real SorterService of test_server.h,
// called through the same kind of stub sorterd uses (here over loopback gRPC): paging
// through jobs and nozzle logs, filters, protobuf's JSON mapping both ways, 404 for an
// unknown job and for another tenant's, the request errors with their HTTP codes, and the
// Authorization header reaching the gRPC handler as its metadata.
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <vector>

#include "server/clock.h"
#include "server/http_api.h"
#include "storage/nozzle_log_file.h"
#include "storage/result_tables.h"
#include "tests/server/test_server.h"

namespace sorter::server::test {
namespace {

using google::protobuf::util::MessageDifferencer;

HttpRequest Get(const std::string& path, std::multimap<std::string, std::string> query = {}) {
  HttpRequest r;
  r.method = "GET";
  r.path = path;
  r.query = std::move(query);
  return r;
}

// Parses a body as protobuf's JSON mapping of T (which fails on any unknown field).
template <typename T>
T Parse(const HttpResponse& response) {
  T message;
  const auto s = google::protobuf::util::JsonStringToMessage(response.body, &message);
  EXPECT_TRUE(s.ok()) << s.ToString() << "\n" << response.body;
  return message;
}

// The error body's "status" (the google.rpc.Code name), checked loosely by substring
// because the body is built by http_status.cc, tested in ErrorBodyIsGoogleRpcShape.
void ExpectError(const HttpResponse& r, int http, const std::string& code_name, const std::string& in_message) {
  EXPECT_EQ(r.status, http) << r.body;
  EXPECT_NE(r.body.find("\"status\":\"" + code_name + "\""), std::string::npos) << r.body;
  EXPECT_NE(r.body.find(in_message), std::string::npos) << r.body;
}

v1::JobSpec SortingSpec() {
  v1::JobSpec spec = MinimalSpec();
  v1::Scenario* sc = spec.mutable_scenario();
  sc->mutable_materials(0)->set_name("sand_lime_brick");
  sc->mutable_sorting()->set_model(v1::SORTING_MODEL_TRACKING);
  sc->mutable_sorting()->set_valve_mode(v1::VALVE_MODE_LAGGED);
  sc->mutable_sorting_run();
  return spec;
}

v1::NozzleLogRow LogRow(int64_t i) {
  v1::NozzleLogRow row;
  row.set_nozzle(static_cast<int>(i % 4));
  row.set_particle(static_cast<uint32_t>(i));
  row.set_issued_at(1e-3 * static_cast<double>(i));
  row.set_effective_start(1e-3 * static_cast<double>(i) + 0.02);
  row.set_effective_end(1e-3 * static_cast<double>(i) + 0.025);
  row.set_narrowed(i % 3 == 0);
  return row;
}

class HttpApiTest : public ::testing::Test {
 protected:
  HttpApiTest() : api_(&server_.sorter()) {}

  // Leases the queued job `id` and completes it as a sorting job with `rows` log rows.
  void CompleteSorting(const std::string& id, const v1::Results& results, int64_t rows) {
    std::optional<storage::JobRecord> leased;
    ASSERT_OK(server_.store()->LeaseNext("w1", 60'000'000, NowMicros(), &leased));
    ASSERT_TRUE(leased.has_value());
    ASSERT_EQ(leased->id, id);
    const std::string name = id + ".h5";
    const std::string path = server_.results_dir() + "/" + name;
    ASSERT_OK(storage::WriteResultFile(path + ".staged", id, "sorting", "{}", results));
    storage::NozzleLogWriter writer;
    ASSERT_OK(writer.Open(path + ".staged", 4));
    storage::NozzleLogRows block;
    for (int64_t i = 0; i < rows; ++i) *block.Add() = LogRow(i);
    ASSERT_OK(writer.Append(block));
    ASSERT_OK(writer.Publish(path));
    ASSERT_OK(server_.store()->Complete(id, leased->lease_token, name, NowMicros()));
  }

  TestServer server_;
  HttpApi api_;
};

TEST_F(HttpApiTest, JobsArePagedInCreationOrderUntilAnEmptyToken) {
  std::vector<std::string> created;
  for (int i = 0; i < 5; ++i) created.push_back(server_.Create(MinimalSpec()).id());
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    std::multimap<std::string, std::string> q = {{"page_size", "2"}};
    if (!token.empty()) q.emplace("page_token", token);
    const HttpResponse r = api_.Handle(Get("/api/v1/jobs", q));
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.content_type, "application/json");
    const auto page = Parse<v1::ListJobsResponse>(r);
    EXPECT_LE(page.jobs_size(), 2);
    for (const v1::Job& j : page.jobs()) seen.push_back(j.id());
    // Default-valued fields are printed: the last page says its token is empty.
    EXPECT_NE(r.body.find("\"nextPageToken\""), std::string::npos);
    token = page.next_page_token();
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(seen, created);
  EXPECT_EQ(pages, 3);  // 2 + 2 + 1
}

TEST_F(HttpApiTest, FilterSelectsByStateAndABadFilterIs400) {
  server_.Create(MinimalSpec());
  EXPECT_EQ(Parse<v1::ListJobsResponse>(api_.Handle(Get("/api/v1/jobs", {{"filter", "state=QUEUED"}}))).jobs_size(), 1);
  EXPECT_EQ(Parse<v1::ListJobsResponse>(api_.Handle(Get("/api/v1/jobs", {{"filter", "state=SUCCEEDED"}}))).jobs_size(), 0);
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"filter", "colour=red"}})), 400, "INVALID_ARGUMENT", "filter");
}

TEST_F(HttpApiTest, QueryParametersAreCheckedByName) {
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"page_size", "two"}})), 400, "INVALID_ARGUMENT", "page_size");
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"page_size", "1001"}})), 400, "INVALID_ARGUMENT", "page_size");
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"pageSize", "2"}})), 400, "INVALID_ARGUMENT", "pageSize");
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"page_size", "2"}, {"page_size", "3"}})), 400, "INVALID_ARGUMENT",
              "more than once");
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"page_token", "garbage"}})), 400, "INVALID_ARGUMENT", "page_token");
}

TEST_F(HttpApiTest, OneJobIsTheGrpcJobInJson) {
  const v1::Job job = server_.Create(MinimalSpec());
  const HttpResponse r = api_.Handle(Get("/api/v1/jobs/" + job.id()));
  ASSERT_EQ(r.status, 200) << r.body;
  v1::Job via_grpc;
  ASSERT_GRPC_OK(server_.Get(job.id(), &via_grpc));
  EXPECT_TRUE(MessageDifferencer::Equals(Parse<v1::Job>(r), via_grpc));
  EXPECT_NE(r.body.find("\"state\":\"JOB_STATE_QUEUED\""), std::string::npos) << r.body;
  // A trailing slash names the same resource.
  EXPECT_EQ(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/")).status, 200);
}

TEST_F(HttpApiTest, UnknownJobAndAnotherTenantsJobAreBoth404) {
  ExpectError(api_.Handle(Get("/api/v1/jobs/doesnotexist")), 404, "NOT_FOUND", "doesnotexist");
  // A job of another tenant, written straight into the store (TenantOf() names every
  // caller "local" until bearer tokens are mapped to tenants, server/tenant.h).
  storage::NewJob other;
  other.tenant = "other";
  other.kind = "adjustment";
  ASSERT_TRUE(MinimalSpec().SerializeToString(&other.spec));
  storage::JobRecord record;
  bool created = false;
  ASSERT_OK(server_.store()->Create(other, NowMicros(), &record, &created));
  for (const std::string view : {"", "/results", "/activations", "/rate_series", "/sweep_table"}) {
    const HttpResponse r = api_.Handle(Get("/api/v1/jobs/" + record.id + view));
    ExpectError(r, 404, "NOT_FOUND", record.id);
  }
  EXPECT_EQ(Parse<v1::ListJobsResponse>(api_.Handle(Get("/api/v1/jobs"))).jobs_size(), 0);
  ExpectError(api_.Handle(Get("/api/v1/jobs", {{"parent", record.id}})), 404, "NOT_FOUND", "parent");
}

TEST_F(HttpApiTest, ResultsOfAQueuedJobAre400FailedPrecondition) {
  const v1::Job job = server_.Create(MinimalSpec());
  ExpectError(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/results")), 400, "FAILED_PRECONDITION", "QUEUED");
}

TEST_F(HttpApiTest, SortingResultsRateSeriesAndActivationPages) {
  const v1::Job job = server_.Create(SortingSpec());
  v1::Results results;
  v1::SortingRateRow* rate = results.mutable_sorting()->add_rates();
  rate->set_particle_class("reject");
  rate->set_rate(0.875);
  rate->set_rate_lo(0.75);
  rate->set_rate_hi(0.95);
  for (int i = 0; i < 3; ++i) results.mutable_sorting()->add_rate_series()->set_time(0.5 + 0.1 * i);
  results.mutable_sorting()->set_nozzle_log_rows(7);
  ASSERT_NO_FATAL_FAILURE(CompleteSorting(job.id(), results, 7));

  const auto full = Parse<v1::Results>(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/results")));
  ASSERT_TRUE(full.has_sorting());
  EXPECT_EQ(full.sorting().rates(0).rate(), 0.875);  // binary64 round trip through JSON text

  const auto series = Parse<v1::SortingResult>(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/rate_series")));
  ASSERT_EQ(series.rate_series_size(), 3);
  EXPECT_EQ(series.rate_series(2).time(), 0.5 + 0.1 * 2);
  EXPECT_EQ(series.rates_size(), 0);

  // 7 rows in pages of 3: 3 + 3 + 1, each row once and in log order.
  std::vector<uint32_t> particles;
  std::string token;
  int pages = 0;
  do {
    std::multimap<std::string, std::string> q = {{"page_size", "3"}};
    if (!token.empty()) q.emplace("page_token", token);
    const HttpResponse r = api_.Handle(Get("/api/v1/jobs/" + job.id() + "/activations", q));
    ASSERT_EQ(r.status, 200) << r.body;
    const auto page = Parse<v1::ListActivationsResponse>(r);
    EXPECT_EQ(page.total_rows(), 7);
    EXPECT_NE(r.body.find("\"totalRows\":\"7\""), std::string::npos) << "int64 is a JSON string: " << r.body;
    for (const auto& row : page.rows()) {
      EXPECT_TRUE(MessageDifferencer::Equals(row, LogRow(row.particle())));
      particles.push_back(row.particle());
    }
    token = page.next_page_token();
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(particles, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(pages, 3);

  // The nozzle filter: rows 1 and 5 are nozzle 1.
  const auto nozzle1 = Parse<v1::ListActivationsResponse>(
      api_.Handle(Get("/api/v1/jobs/" + job.id() + "/activations", {{"nozzle", "1"}})));
  ASSERT_EQ(nozzle1.rows_size(), 2);
  EXPECT_EQ(nozzle1.rows(1).particle(), 5u);
  ExpectError(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/activations", {{"nozzle", "-1"}})), 400,
              "INVALID_ARGUMENT", "nozzle");
  ExpectError(api_.Handle(Get("/api/v1/jobs/" + job.id() + "/sweep_table")), 400, "FAILED_PRECONDITION", "sweep");
}

TEST_F(HttpApiTest, UnknownRoutesAre404AndWritesAre405) {
  ExpectError(api_.Handle(Get("/api/v1/nothing")), 404, "NOT_FOUND", "/api/v1/nothing");
  ExpectError(api_.Handle(Get("/api/v2/jobs")), 404, "NOT_FOUND", "/api/v2/jobs");
  ExpectError(api_.Handle(Get("/api/v1/jobs/a/b/c")), 404, "NOT_FOUND", "/api/v1/jobs/a/b/c");
  HttpRequest put = Get("/api/v1/jobs");
  put.method = "PUT";
  EXPECT_EQ(api_.Handle(put).status, 405);
  EXPECT_EQ(api_.Handle(put).allow, "GET, HEAD, POST");
  HttpRequest post = Get("/api/v1/jobs/x/results");
  post.method = "POST";
  post.content_type = "application/json";
  EXPECT_EQ(api_.Handle(post).status, 405);
}

HttpRequest Post(const std::string& path, const std::string& body, const std::string& type = "application/json") {
  HttpRequest r;
  r.method = "POST";
  r.path = path;
  r.body = body;
  r.content_type = type;
  return r;
}

// Create, cancel and retry over HTTP are the gRPC calls: the job appears in the store as
// CreateJob queues it, the errors are CreateJob's (a field named), and cancel and retry
// move it as CancelJob and RetryJob do.
TEST_F(HttpApiTest, CreateCancelAndRetryAreTheGrpcCalls) {
  v1::CreateJobRequest create;
  *create.mutable_spec() = SortingSpec();
  std::string body;
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(create, &body).ok());
  const HttpResponse created = api_.Handle(Post("/api/v1/jobs", body));
  ASSERT_EQ(created.status, 200) << created.body;
  const v1::Job job = Parse<v1::Job>(created);
  EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED);
  const std::string id = job.name().substr(job.name().find('/') + 1);
  EXPECT_EQ(Parse<v1::Job>(api_.Handle(Get("/api/v1/jobs/" + id))).name(), job.name());

  const v1::Job cancelled = Parse<v1::Job>(api_.Handle(Post("/api/v1/jobs/" + id + ":cancel", "")));
  EXPECT_EQ(cancelled.state(), v1::JOB_STATE_CANCELLED);
  // RetryJob's own rule comes through: a cancelled job is not retried.
  ExpectError(api_.Handle(Post("/api/v1/jobs/" + id + ":retry", "")), 400, "FAILED_PRECONDITION",
              "only FAILED and DEAD_LETTER jobs can be retried");
  // A second job that a worker failed is queued again.
  const v1::Job second = Parse<v1::Job>(api_.Handle(Post("/api/v1/jobs", body)));
  const std::string second_id = second.name().substr(second.name().find('/') + 1);
  std::optional<storage::JobRecord> leased;
  ASSERT_OK(server_.store()->LeaseNext("w1", 60'000'000, NowMicros(), &leased));
  ASSERT_TRUE(leased.has_value());
  ASSERT_EQ(leased->id, second_id);
  ASSERT_OK(server_.store()->Fail(second_id, leased->lease_token, 13, "worker failed", NowMicros()));
  const v1::Job retried = Parse<v1::Job>(api_.Handle(Post("/api/v1/jobs/" + second_id + ":retry", "{}")));
  EXPECT_EQ(retried.state(), v1::JOB_STATE_QUEUED);

  ExpectError(api_.Handle(Post("/api/v1/jobs", body, "text/plain")), 415, "INVALID_ARGUMENT", "application/json");
  ExpectError(api_.Handle(Post("/api/v1/jobs", "{\"spek\": {}}")), 400, "INVALID_ARGUMENT", "spek");
  v1::CreateJobRequest bad = create;
  bad.mutable_spec()->mutable_scenario()->mutable_sorting_run()->set_duration(-1);
  body.clear();  // MessageToJsonString appends
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(bad, &body).ok());
  ExpectError(api_.Handle(Post("/api/v1/jobs", body)), 400, "INVALID_ARGUMENT", "sorting_run.duration");
  ExpectError(api_.Handle(Post("/api/v1/jobs/nosuch:cancel", "")), 404, "NOT_FOUND", "nosuch");
  ExpectError(api_.Handle(Post("/api/v1/jobs/" + second_id + ":retry", "{\"force\": true}")), 400, "INVALID_ARGUMENT",
              "takes no body");
}

TEST_F(HttpApiTest, CapabilitiesListTheRunKinds) {
  const auto caps = Parse<v1::Capabilities>(api_.Handle(Get("/api/v1/capabilities")));
  EXPECT_EQ(caps.engine_version(), "0.1.0");
  EXPECT_NE(std::find(caps.run_kinds().begin(), caps.run_kinds().end(), "sorting"), caps.run_kinds().end());
}

// A SorterService that records the authorization metadata of GetJob and answers NOT_FOUND,
// as the real one does for a job the caller's tenant does not own.
class RecordingService final : public v1::SorterService::Service {
 public:
  grpc::Status GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest*, v1::Job*) override {
    const auto& md = ctx->client_metadata();
    const auto it = md.find("authorization");
    seen = it == md.end() ? "<none>" : std::string(it->second.data(), it->second.size());
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "no job");
  }
  std::string seen;
};

TEST(HttpApiAuth, TheAuthorizationHeaderReachesTheHandlerAsMetadata) {
  RecordingService service;
  grpc::ServerBuilder builder;
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  auto stub = v1::SorterService::NewStub(server->InProcessChannel(grpc::ChannelArguments()));
  HttpApi api(stub.get());
  HttpRequest r = Get("/api/v1/jobs/x");
  r.authorization = "Bearer t0ken";
  EXPECT_EQ(api.Handle(r).status, 404);
  EXPECT_EQ(service.seen, "Bearer t0ken");
  r.authorization.clear();
  api.Handle(r);
  EXPECT_EQ(service.seen, "<none>");
  server->Shutdown();
}

}  // namespace
}  // namespace sorter::server::test
