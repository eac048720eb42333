// SorterService through a real gRPC server (tests/server/test_server.h).
#include "server/sorter_service.h"

#include <google/protobuf/descriptor.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "grpc/health/v1/health.grpc.pb.h"
#include "reflection_probe.pb.h"
#include "tests/server/test_server.h"

namespace sorter::server {
namespace {

using test::MinimalSpec;
using test::TestServer;
namespace probe = ::sorter::reflection_probe;

grpc::Status CreateRaw(TestServer& server, const v1::JobSpec& spec, v1::Job* job) {
  grpc::ClientContext ctx;
  v1::CreateJobRequest req;
  *req.mutable_spec() = spec;
  return server.sorter().CreateJob(&ctx, req, job);
}

int CountJobs(TestServer& server) {
  v1::ListJobsResponse resp;
  const grpc::Status s = server.List(1000, "", "", &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return resp.jobs_size();
}

void ExpectServerAnswers(TestServer& server) {
  grpc::ClientContext ctx;
  v1::Capabilities caps;
  const grpc::Status s = server.sorter().GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(caps.engine_version(), "0.1.0");
}

// ---- validation through CreateJob -------------------------------------------------------

struct InvalidCase {
  const char* name;
  std::function<void(v1::JobSpec*)> mutate;
  std::vector<std::string> expected;  // substrings of the error message
};

// Test names (ctest lists them) show the case, not a byte dump of the struct.
void PrintTo(const InvalidCase& c, std::ostream* os) { *os << c.name; }

class CreateJobValidation : public ::testing::TestWithParam<InvalidCase> {};

TEST_P(CreateJobValidation, IsInvalidArgumentNamingFieldAndRangeAndQueuesNothing) {
  TestServer server;
  v1::JobSpec spec = MinimalSpec();
  GetParam().mutate(&spec);
  v1::Job job;
  const grpc::Status s = CreateRaw(server, spec, &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  for (const std::string& part : GetParam().expected) {
    EXPECT_NE(s.error_message().find(part), std::string::npos)
        << "missing \"" << part << "\" in: " << s.error_message();
  }
  EXPECT_EQ(CountJobs(server), 0);
  ExpectServerAnswers(server);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CreateJobValidation,
    ::testing::Values(
        InvalidCase{"NegativeVelocity",
                    [](v1::JobSpec* s) { s->mutable_scenario()->mutable_adjustment()->add_belt_velocities(-1); },
                    {"spec.scenario.adjustment.belt_velocities[0]", "(0, 10] m/s", "got -1"}},
        InvalidCase{"NanVelocity",
                    [](v1::JobSpec* s) {
                      s->mutable_scenario()->mutable_adjustment()->add_belt_velocities(1.0);
                      s->mutable_scenario()->mutable_adjustment()->add_belt_velocities(std::nan(""));
                    },
                    {"spec.scenario.adjustment.belt_velocities[1]", "(0, 10] m/s", "got nan"}},
        InvalidCase{"ZeroMass", [](v1::JobSpec* s) { s->mutable_scenario()->mutable_materials(0)->set_mass_min(0); },
                    {"spec.scenario.materials[0].mass_min", "(0, 1] kg", "got 0"}},
        InvalidCase{"EmptyMaterials", [](v1::JobSpec* s) { s->mutable_scenario()->clear_materials(); },
                    {"spec.scenario.materials", "at least 1 material"}},
        InvalidCase{"MillionBeltVelocities",
                    [](v1::JobSpec* s) {
                      auto* v = s->mutable_scenario()->mutable_adjustment()->mutable_belt_velocities();
                      v->Reserve(1'000'000);
                      for (int i = 0; i < 1'000'000; ++i) v->Add(1.0);
                    },
                    {"spec.scenario.adjustment.belt_velocities", "at most 200", "got 1000000"}},
        InvalidCase{"UnknownEnum",
                    [](v1::JobSpec* s) {
                      s->mutable_scenario()->mutable_adjustment()->mutable_integration()->set_integrator(
                          static_cast<v1::Integrator>(7));
                    },
                    {"spec.scenario.adjustment.integration.integrator", "unknown value 7",
                     "INTEGRATOR_FORWARD_EULER"}},
        InvalidCase{"NoRunKind", [](v1::JobSpec* s) { s->mutable_scenario()->clear_run(); },
                    {"spec.scenario.run: required; supported kinds: adjustment, transport, scene"}}),
    [](const ::testing::TestParamInfo<InvalidCase>& info) { return std::string(info.param.name); });

TEST(SorterService, MinimalAdjustmentIsQueued) {
  TestServer server;
  v1::Job job;
  ASSERT_GRPC_OK(CreateRaw(server, MinimalSpec(), &job));
  EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_QUEUED);
  EXPECT_EQ(job.run_kind(), "adjustment");
  EXPECT_EQ(job.name(), "jobs/" + job.id());
  EXPECT_TRUE(job.has_create_time());
  v1::Job again;
  ASSERT_GRPC_OK(server.Get(job.id(), &again));
  EXPECT_EQ(again.id(), job.id());
  EXPECT_EQ(again.spec().SerializeAsString(), MinimalSpec().SerializeAsString());
  ASSERT_GRPC_OK(server.Get(job.name(), &again));  // the resource name works too
}

// ---- jobs -------------------------------------------------------------------------------

TEST(SorterService, RepeatedRequestIdGivesOneJob) {
  TestServer server;
  const v1::Job a = server.Create(MinimalSpec(), "req-42");
  v1::JobSpec other = MinimalSpec();
  other.set_label("a different spec, same key");
  const v1::Job b = server.Create(other, "req-42");
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(b.request_id(), "req-42");
  EXPECT_EQ(b.spec().label(), "");  // the job created first
  EXPECT_EQ(CountJobs(server), 1);
  server.Create(MinimalSpec(), "req-43");
  server.Create(MinimalSpec());  // no key: never deduplicated
  server.Create(MinimalSpec());
  EXPECT_EQ(CountJobs(server), 4);
}

TEST(SorterService, ListPagesThroughEveryJobOnce) {
  TestServer server;
  std::vector<std::string> created;
  for (int i = 0; i < 50; ++i) created.push_back(server.Create(MinimalSpec()).id());
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    v1::ListJobsResponse resp;
    ASSERT_GRPC_OK(server.List(7, token, "", &resp));
    EXPECT_LE(resp.jobs_size(), 7);
    for (const v1::Job& j : resp.jobs()) seen.push_back(j.id());
    token = resp.next_page_token();
    ASSERT_LT(++pages, 20);
  } while (!token.empty());
  EXPECT_EQ(pages, 8);  // 7 * 7 + 1
  EXPECT_EQ(seen, created);  // oldest first, each exactly once

  v1::ListJobsResponse defaults;
  ASSERT_GRPC_OK(server.List(0, "", "", &defaults));
  EXPECT_EQ(defaults.jobs_size(), 50);
  EXPECT_EQ(defaults.next_page_token(), "");
}

TEST(SorterService, ListRefusesBadPageSizeTokenAndFilter) {
  TestServer server;
  v1::ListJobsResponse resp;
  grpc::Status s = server.List(1001, "", "", &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("page_size"), std::string::npos);
  s = server.List(-1, "", "", &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_GRPC_OK(server.List(1000, "", "", &resp));
  s = server.List(10, "not-a-token", "", &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("page_token"), std::string::npos);
  s = server.List(10, "", "owner=me", &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("filter"), std::string::npos);
}

TEST(SorterService, ListFilters) {
  TestServer server;
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(server.Create(MinimalSpec()).id());
  for (int i : {1, 3}) {
    v1::Job job;
    ASSERT_GRPC_OK(server.Cancel(ids[i], &job));
  }
  auto list = [&](const std::string& filter) {
    v1::ListJobsResponse resp;
    const grpc::Status s = server.List(100, "", filter, &resp);
    EXPECT_TRUE(s.ok()) << filter << ": " << s.error_message();
    std::vector<std::string> out;
    for (const v1::Job& j : resp.jobs()) out.push_back(j.id());
    return out;
  };
  EXPECT_EQ(list("state=CANCELLED"), (std::vector<std::string>{ids[1], ids[3]}));
  EXPECT_EQ(list("state=JOB_STATE_QUEUED"), (std::vector<std::string>{ids[0], ids[2], ids[4]}));
  EXPECT_EQ(list("state=queued AND kind=adjustment"), (std::vector<std::string>{ids[0], ids[2], ids[4]}));
  EXPECT_EQ(list("kind=adjustment").size(), 5u);
  EXPECT_TRUE(list("state=SUCCEEDED").empty());

  // Filtered pages: tokens continue within the filter.
  v1::ListJobsResponse page;
  ASSERT_GRPC_OK(server.List(2, "", "state=QUEUED", &page));
  ASSERT_EQ(page.jobs_size(), 2);
  ASSERT_FALSE(page.next_page_token().empty());
  v1::ListJobsResponse rest;
  ASSERT_GRPC_OK(server.List(2, page.next_page_token(), "state=QUEUED", &rest));
  ASSERT_EQ(rest.jobs_size(), 1);
  EXPECT_EQ(rest.jobs(0).id(), ids[4]);
  EXPECT_EQ(rest.next_page_token(), "");
}

TEST(SorterService, CancelQueuedJob) {
  TestServer server;
  const v1::Job job = server.Create(MinimalSpec());
  v1::Job cancelled;
  ASSERT_GRPC_OK(server.Cancel(job.id(), &cancelled));
  EXPECT_EQ(cancelled.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(cancelled.stage(), v1::JOB_STAGE_DONE);
  EXPECT_TRUE(cancelled.cancel_requested());
  EXPECT_TRUE(cancelled.has_end_time());
  // Nothing left to lease.
  v1::LeaseJobResponse lease;
  ASSERT_GRPC_OK(server.Lease("w1", &lease));
  EXPECT_FALSE(lease.leased());
  // Cancelling again returns the finished job unchanged.
  v1::Job again;
  ASSERT_GRPC_OK(server.Cancel(job.id(), &again));
  EXPECT_EQ(again.state(), v1::JOB_STATE_CANCELLED);
}

TEST(SorterService, GetResultsBeforeCompletionIsFailedPrecondition) {
  TestServer server;
  const v1::Job job = server.Create(MinimalSpec());
  grpc::ClientContext ctx;
  v1::GetResultsRequest req;
  req.set_id(job.id());
  v1::Results results;
  grpc::Status s = server.sorter().GetResults(&ctx, req, &results);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(s.error_message(), "job " + job.id() + " is JOB_STATE_QUEUED; results exist once it SUCCEEDED");

  v1::LeaseJobResponse lease;
  ASSERT_GRPC_OK(server.Lease("w1", &lease));
  grpc::ClientContext ctx2;
  s = server.sorter().GetResults(&ctx2, req, &results);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("is JOB_STATE_RUNNING; results exist once it SUCCEEDED"), std::string::npos);
}

TEST(SorterService, UnknownIdsAreNotFound) {
  TestServer server;
  v1::Job job;
  EXPECT_EQ(server.Get("j0000000000000000", &job).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server.Cancel("j0000000000000000", &job).error_code(), grpc::StatusCode::NOT_FOUND);
  {
    grpc::ClientContext ctx;
    v1::GetResultsRequest req;
    req.set_id("j0000000000000000");
    v1::Results results;
    EXPECT_EQ(server.sorter().GetResults(&ctx, req, &results).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    grpc::ClientContext ctx;
    v1::WatchJobRequest req;
    req.set_id("j0000000000000000");
    auto reader = server.sorter().WatchJob(&ctx, req);
    v1::Job update;
    EXPECT_FALSE(reader->Read(&update));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
  }
  EXPECT_EQ(server.Get("", &job).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(SorterService, WatchOfAFinishedJobSendsItOnceAndEnds) {
  TestServer server;
  const v1::Job job = server.Create(MinimalSpec());
  v1::Job cancelled;
  ASSERT_GRPC_OK(server.Cancel(job.id(), &cancelled));
  grpc::ClientContext ctx;
  v1::WatchJobRequest req;
  req.set_id(job.id());
  auto reader = server.sorter().WatchJob(&ctx, req);
  v1::Job update;
  ASSERT_TRUE(reader->Read(&update));
  EXPECT_EQ(update.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_FALSE(reader->Read(&update));
  ASSERT_GRPC_OK(reader->Finish());
}

TEST(SorterService, WatchEndsWhenTheClientCancels) {
  TestServer server;
  const v1::Job job = server.Create(MinimalSpec());
  grpc::ClientContext ctx;
  v1::WatchJobRequest req;
  req.set_id(job.id());
  auto reader = server.sorter().WatchJob(&ctx, req);
  v1::Job update;
  ASSERT_TRUE(reader->Read(&update));
  EXPECT_EQ(update.state(), v1::JOB_STATE_QUEUED);
  ctx.TryCancel();
  EXPECT_FALSE(reader->Read(&update));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  // The server side ends too: shutting the server down (in ~TestServer) does not hang.
}

TEST(SorterService, Capabilities) {
  TestServer server;
  grpc::ClientContext ctx;
  v1::Capabilities caps;
  ASSERT_GRPC_OK(server.sorter().GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps));
  EXPECT_EQ(caps.engine_version(), "0.1.0");
  EXPECT_EQ(std::vector<std::string>(caps.run_kinds().begin(), caps.run_kinds().end()),
            (std::vector<std::string>{"adjustment", "transport", "scene", "sorting", "sweep", "static_repose",
                                      "rotating_drum", "plate_impact", "calibration", "convergence"}));
  EXPECT_EQ(std::vector<std::string>(caps.integrators().begin(), caps.integrators().end()),
            (std::vector<std::string>{"INTEGRATOR_FORWARD_EULER", "INTEGRATOR_HEUN", "INTEGRATOR_RK4",
                                      "INTEGRATOR_DORMAND_PRINCE45"}));
  EXPECT_EQ(caps.max_belt_velocities(), 200);
  EXPECT_EQ(caps.max_population(), 10000);
}

// ---- health and reflection --------------------------------------------------------------

TEST(ServerSetup, HealthCheckIsServing) {
  TestServer server;
  auto health = grpc::health::v1::Health::NewStub(server.channel());
  for (const char* service : {"", "sorter.v1.SorterService", "sorter.v1.WorkerService"}) {
    grpc::ClientContext ctx;
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    ASSERT_GRPC_OK(health->Check(&ctx, req, &resp));
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
  grpc::ClientContext ctx;
  grpc::health::v1::HealthCheckRequest req;
  req.set_service("no.such.Service");
  grpc::health::v1::HealthCheckResponse resp;
  EXPECT_EQ(health->Check(&ctx, req, &resp).error_code(), grpc::StatusCode::NOT_FOUND);
}

// One request/response exchange with grpc.reflection.v1alpha.
probe::ReflectionResponse Reflect(TestServer& server, const probe::ReflectionRequest& request) {
  grpc::ClientContext ctx;
  const grpc::internal::RpcMethod method("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                                         grpc::internal::RpcMethod::BIDI_STREAMING);
  std::unique_ptr<grpc::ClientReaderWriter<probe::ReflectionRequest, probe::ReflectionResponse>> stream(
      grpc::internal::ClientReaderWriterFactory<probe::ReflectionRequest, probe::ReflectionResponse>::Create(
          server.channel().get(), method, &ctx));
  probe::ReflectionResponse response;
  EXPECT_TRUE(stream->Write(request));
  stream->WritesDone();
  EXPECT_TRUE(stream->Read(&response));
  probe::ReflectionResponse extra;
  while (stream->Read(&extra)) {
  }
  const grpc::Status s = stream->Finish();
  EXPECT_TRUE(s.ok()) << s.error_message();
  return response;
}

TEST(ServerSetup, ReflectionListsAndDescribesEveryService) {
  TestServer server;
  probe::ReflectionRequest list;
  list.set_list_services("");
  const probe::ReflectionResponse listed = Reflect(server, list);
  std::set<std::string> names;
  for (const auto& s : listed.list_services_response().service()) names.insert(s.name());
  for (const char* want : {"sorter.v1.SorterService", "sorter.v1.WorkerService", "grpc.health.v1.Health"}) {
    EXPECT_TRUE(names.count(want)) << want;
    // STACK.md pitfall 3: tools then ask for the file of each service; the health service
    // must have descriptors too.
    probe::ReflectionRequest file;
    file.set_file_containing_symbol(want);
    const probe::ReflectionResponse described = Reflect(server, file);
    EXPECT_TRUE(described.has_file_descriptor_response())
        << want << ": " << described.error_response().error_message();
  }
}

}  // namespace
}  // namespace sorter::server
