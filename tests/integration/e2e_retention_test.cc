// Retention on a real sorterd (docs/job-lifecycle.md "Retention"): with
// --result-retention-days set to a few seconds, a finished job's result file is removed by
// the server's own pass, the job record stays with its removal time, and GetResults says
// when the files went. A result file no job names (what a crash between a removal's record
// and its deletion leaves) is removed when the server starts again; the job record is
// still there after the restart.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "job_rpc.h"
#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {
namespace {

namespace fs = std::filesystem;

v1::Job GetJob(v1::SorterService::Stub* stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job job;
  EXPECT_TRUE(stub->GetJob(&ctx, req, &job).ok());
  return job;
}

TEST(Retention, TheServerRemovesExpiredResultsKeepsTheRecordAndCleansUpAtStart) {
  const std::string data = MakeTempDir("sorter-e2e-retention");
  ASSERT_FALSE(data.empty());
  ServerProcess server;
  // 2e-5 days = 1.7 s; a pass every 0.2 s.
  server.set_extra_args({"--result-retention-days", "0.00002", "--retention-sweep-seconds", "0.2"});
  std::string error;
  ASSERT_TRUE(server.Start(data + "/data", 1, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  v1::Job job, last;
  CreateAndWatchToSuccess(stub.get(), SmallAdjustmentJob("retention", 7), 120, &job, &last);
  if (HasFatalFailure()) return;
  const fs::path file = fs::path(data) / "data" / "results" / last.result_file();

  v1::Job now = GetJob(stub.get(), job.id());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!now.has_results_remove_time() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    now = GetJob(stub.get(), job.id());
  }
  ASSERT_TRUE(now.has_results_remove_time()) << "the retention pass never removed the result";
  EXPECT_EQ(now.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_GE(now.results_remove_time().seconds(), last.end_time().seconds() + 1);
  EXPECT_FALSE(fs::exists(file)) << file;
  {
    grpc::ClientContext ctx;
    v1::GetResultsRequest req;
    req.set_id(job.id());
    v1::Results results;
    const grpc::Status s = stub->GetResults(&ctx, req, &results);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_NE(s.error_message().find("were removed at"), std::string::npos) << s.error_message();
  }

  // A result file no stored job names; and a file of someone else that must stay.
  ASSERT_EQ(server.Stop(), 0);
  const fs::path orphan = fs::path(data) / "data" / "results" / "jfeedfacefeedface-a1.h5";
  const fs::path foreign = fs::path(data) / "data" / "results" / "README";
  std::ofstream(orphan) << "left by a crash";
  std::ofstream(foreign) << "an operator's note";
  ASSERT_TRUE(server.Start(data + "/data", 0, &error)) << error;
  stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  EXPECT_FALSE(fs::exists(orphan));
  EXPECT_TRUE(fs::exists(foreign));
  EXPECT_TRUE(GetJob(stub.get(), job.id()).has_results_remove_time()) << "the record survives the restart";
  EXPECT_EQ(server.Stop(), 0);
  fs::remove_all(data);
}

}  // namespace
}  // namespace sorter::testing
