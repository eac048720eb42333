// End to end for the calibration run kinds: scenarios/calibration/small_rotating_drum.json
// through a real sorterd and sorter-worker (a real DEM run), GetResults against the HDF5
// file read back, and sorterctl's tables.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "job_rpc.h"
#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "storage/result_tables.h"

namespace sorter::testing {
namespace {

TEST(EndToEndCalibration, SmallRotatingDrumGivesAnglesBelowTheCriticalSpeed) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/calibration/small_rotating_drum.json");
  std::stringstream text;
  text << in.rdbuf();
  v1::CreateJobRequest create;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), create.mutable_spec()->mutable_scenario()).ok());
  const v1::RotatingDrumSetup& setup = create.spec().scenario().rotating_drum().setup();

  const std::string data = MakeTempDir("sorter-e2e-calibration");
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 1, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  // A speed past centrifuging is refused before anything is queued.
  {
    v1::CreateJobRequest bad = create;
    bad.mutable_spec()->mutable_scenario()->mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(0, 200.0);
    v1::Job unused;
    grpc::ClientContext ctx;
    const grpc::Status s = stub->CreateJob(&ctx, bad, &unused);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(s.error_message().find("149.55 rpm"), std::string::npos) << s.error_message();
  }

  v1::Job job, last;
  ASSERT_NO_FATAL_FAILURE(CreateAndWatchToSuccess(stub.get(), create, 240, &job, &last));
  EXPECT_EQ(job.run_kind(), "rotating_drum");
  v1::Results served;
  ASSERT_NO_FATAL_FAILURE(GetJobResults(stub.get(), job.id(), &served));
  ASSERT_TRUE(served.has_rotating_drum());
  const v1::RotatingDrumResult& d = served.rotating_drum();
  ASSERT_EQ(d.points_size(), setup.speeds_rpm_size() * setup.seeds_size());
  ASSERT_EQ(d.speeds_size(), setup.speeds_rpm_size());
  ASSERT_EQ(d.summary_size(), 1);
  EXPECT_NEAR(d.summary(0).critical_speed_rpm(), 149.546, 1e-3);
  for (int i = 0; i < d.points_size(); ++i) {
    const v1::RotatingDrumPointRow& p = d.points(i);
    SCOPED_TRACE(std::to_string(p.speed_rpm()) + " rpm");
    EXPECT_EQ(p.speed_rpm(), setup.speeds_rpm(i));
    EXPECT_TRUE(std::isfinite(p.angle_deg()));
    EXPECT_GT(p.angle_deg(), 10.0);  // a bed carried up by the mantle, not a flat pool
    EXPECT_LT(p.angle_deg(), 70.0);
    EXPECT_GT(p.samples(), 0);
    EXPECT_EQ(p.lost(), 0);
    EXPECT_GT(p.clumps(), 0);
  }
  // Faster turns tilt the bed more (the trend test: 31.7 deg at 10 rpm, 36.2 at 80 rpm).
  EXPECT_GT(d.speeds(1).mean_angle_deg(), d.speeds(0).mean_angle_deg());
  EXPECT_NEAR(d.speeds(1).froude_number(), std::pow(80.0 / 149.546, 2), 1e-4);

  // The file on disk, read independently of the server, holds the same rows.
  v1::Results file;
  const Status read = storage::ReadResultFile(served.result_path(), &file);
  ASSERT_TRUE(read.ok()) << read.ToString();
  ASSERT_EQ(file.rotating_drum().points_size(), d.points_size());
  EXPECT_EQ(file.rotating_drum().points(0).angle_deg(), d.points(0).angle_deg());

  std::string out;
  const int code = RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", job.id()}, &out);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("rotating drum speeds"), std::string::npos) << out;
  EXPECT_NE(out.find("critical speed (centrifuging): 149.5 rpm"), std::string::npos) << out;
  EXPECT_EQ(server.Stop(), 0);
  std::filesystem::remove_all(data);
}

}  // namespace
}  // namespace sorter::testing
