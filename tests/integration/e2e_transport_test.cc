// End to end for the transport run kind: scenarios/small_transport.json through a real
// sorterd and sorter-worker (a real DEM run, tens of seconds), the HDF5 file read back,
// and sorterctl's tables.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "job_rpc.h"
#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "storage/result_tables.h"

namespace sorter::testing {
namespace {

TEST(EndToEndTransport, SmallStudyGivesPlausibleEdgeRows) {
  const std::string scenario_path = std::string(SORTER_SCENARIO_DIR) + "/small_transport.json";
  std::ifstream in(scenario_path);
  std::stringstream text;
  text << in.rdbuf();
  v1::CreateJobRequest create;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), create.mutable_spec()->mutable_scenario()).ok());
  const v1::TransportRun& run = create.spec().scenario().transport();

  const std::string data = MakeTempDir("sorter-e2e-transport");
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 1, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  v1::Job job, last;
  ASSERT_NO_FATAL_FAILURE(CreateAndWatchToSuccess(stub.get(), create, 240, &job, &last));
  EXPECT_EQ(job.run_kind(), "transport");
  v1::Results served;
  ASSERT_NO_FATAL_FAILURE(GetJobResults(stub.get(), job.id(), &served));
  ASSERT_TRUE(served.has_transport());

  // The file on disk, read independently of the server.
  v1::Results file;
  std::string effective_json;
  const Status read = storage::ReadResultFile(served.result_path(), &file, &effective_json);
  ASSERT_TRUE(read.ok()) << read.ToString();
  const v1::TransportResult& t = file.transport();
  ASSERT_EQ(t.points_size(), run.belt_velocities_size() * run.mass_flows_size());
  ASSERT_EQ(t.edge_size(), t.points_size() * run.feed_size());
  for (const v1::TransportEdgeRow& e : t.edge()) {
    SCOPED_TRACE(e.material() + " at " + std::to_string(e.belt_velocity()) + " m/s");
    EXPECT_GT(e.count(), 0);
    EXPECT_GT(e.mean_velocity(), 0.0);
    EXPECT_LT(e.mean_velocity(), 1.5 * e.belt_velocity());
    EXPECT_LE(e.velocity_p05(), e.velocity_p95());
  }
  EXPECT_GT(t.points(0).inserted(), 0);
  EXPECT_GT(t.histogram_size(), 0);
  EXPECT_GT(t.time_series_size(), 0);
  EXPECT_EQ(served.transport().edge_size(), t.edge_size());
  // The effective scenario spells the defaults out.
  v1::Scenario effective;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(effective_json, &effective).ok());
  EXPECT_TRUE(effective.transport().has_sample_interval());
  EXPECT_EQ(effective.transport().dem().pairs_size(), 7);

  std::string out;
  const int code = RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", job.id()}, &out);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("transport edge (50 g/s)"), std::string::npos) << out;
  EXPECT_NE(out.find("transport points"), std::string::npos) << out;
  EXPECT_NE(out.find("sand_lime_brick"), std::string::npos) << out;
  const int json = RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", job.id(), "--format", "json"},
                              &out);
  EXPECT_EQ(json, 0) << out;
  EXPECT_NE(out.find("\"meanVelocity\""), std::string::npos) << out;
  // watch --format json: the job as JSON lines (a finished job: its one terminal state).
  const int watched = RunCommand({SORTERCTL_PATH, "--server", server.address(), "watch", job.id(), "--format", "json"},
                                 &out);
  EXPECT_EQ(watched, 0) << out;
  std::istringstream lines(out);
  std::string line, last_line;
  int parsed = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    v1::Job update;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(line, &update).ok()) << line;
    EXPECT_EQ(update.id(), job.id());
    EXPECT_NE(line.find("\"runKind\""), std::string::npos) << line;
    last_line = line;
    ++parsed;
  }
  ASSERT_GE(parsed, 1) << out;
  EXPECT_NE(last_line.find("JOB_STATE_SUCCEEDED"), std::string::npos) << last_line;
  EXPECT_EQ(server.Stop(), 0);
  std::filesystem::remove_all(data);
}

}  // namespace
}  // namespace sorter::testing
