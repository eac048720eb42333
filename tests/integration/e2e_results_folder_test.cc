// Fault: the server cannot write its results folder (docs/load-and-faults.md). The tests
// run as root, which permission bits do not stop, so the folder is made unusable instead:
// while sorterd runs, its results/ is moved away and a regular file put in its place
// (every file operation under it fails with ENOTDIR, as on a folder that vanished or a
// mount gone bad). A job that finishes then cannot store its result:
//  - it ends FAILED (or DEAD_LETTER, should the server retry it first) with an error that
//    names the results folder and the cause;
//  - no partial result file is left under a final (or temporary) name;
//  - the server keeps serving: the job finished before is intact, and once the folder is
//    back, a new job runs to SUCCEEDED and both results read.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>

#include "job_rpc.h"
#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {
namespace {

namespace fs = std::filesystem;

bool Terminal(v1::JobState s) { return s >= v1::JOB_STATE_SUCCEEDED; }

// Watches the job to a terminal state (or the deadline); returns the last update.
v1::Job WatchToEnd(v1::SorterService::Stub* stub, const std::string& id, int seconds) {
  v1::WatchJobRequest req;
  req.set_id(id);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  auto reader = stub->WatchJob(&ctx, req);
  v1::Job last;
  for (v1::Job job; reader->Read(&job);) last = job;
  reader->Finish();
  return last;
}

TEST(ResultsFolder, AnUnwritableResultsFolderFailsTheJobClearlyAndTheServerKeepsServing) {
  const std::string data = MakeTempDir("sorter-results-fault");
  ASSERT_FALSE(data.empty());
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 1, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  const fs::path results = fs::path(data) / "results";

  // A job finished before the fault.
  v1::Job before, before_last;
  CreateAndWatchToSuccess(stub.get(), SmallAdjustmentJob("folder-before", 101), 120, &before, &before_last);
  if (HasFatalFailure()) return;

  // The fault: results/ replaced by a regular file.
  const fs::path saved = fs::path(data) / "results.saved";
  fs::rename(results, saved);
  { std::ofstream(results.string()) << "not a folder\n"; }

  v1::Job broken;
  {
    grpc::ClientContext ctx;
    const grpc::Status s = stub->CreateJob(&ctx, SmallAdjustmentJob("folder-broken", 102), &broken);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  const v1::Job ended = WatchToEnd(stub.get(), broken.id(), 240);
  ASSERT_TRUE(ended.state() == v1::JOB_STATE_FAILED || static_cast<int>(ended.state()) == 6)
      << "job " << broken.id() << " ended " << v1::JobState_Name(ended.state()) << ": " << ended.error().message();
  const std::string message = ended.error().message();
  EXPECT_NE(message.find(results.string()), std::string::npos) << "the error must name the folder: " << message;
  EXPECT_NE(message.find("Not a directory"), std::string::npos) << "the error must name the cause: " << message;

  // The server still serves; the job finished before is untouched.
  {
    v1::GetJobRequest get;
    get.set_id(before.id());
    grpc::ClientContext ctx;
    v1::Job again;
    ASSERT_TRUE(stub->GetJob(&ctx, get, &again).ok());
    EXPECT_EQ(again.state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(again.result_file(), before_last.result_file());
  }

  // Repair the folder: nothing of the failed job is in it, and the service works again.
  fs::remove(results);
  fs::rename(saved, results);
  for (const auto& entry : fs::directory_iterator(results)) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(name.rfind(broken.id(), 0), 0u) << "left over from the failed job: " << name;
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "partial upload left over: " << name;
  }
  v1::Job after, after_last;
  CreateAndWatchToSuccess(stub.get(), SmallAdjustmentJob("folder-after", 103), 120, &after, &after_last);
  if (HasFatalFailure()) return;
  v1::Results r1, r3;
  GetJobResults(stub.get(), before.id(), &r1);
  GetJobResults(stub.get(), after.id(), &r3);
  EXPECT_EQ(r1.adjustment().rows_size(), 4);
  EXPECT_EQ(r3.adjustment().rows_size(), 4);

  // The store holds exactly the three jobs, each in its final state.
  v1::ListJobsRequest list;
  list.set_page_size(100);
  grpc::ClientContext ctx;
  v1::ListJobsResponse page;
  ASSERT_TRUE(stub->ListJobs(&ctx, list, &page).ok());
  ASSERT_EQ(page.jobs_size(), 3);
  for (const v1::Job& job : page.jobs()) {
    EXPECT_TRUE(Terminal(job.state())) << job.id();
    if (job.id() == broken.id()) {
      EXPECT_NE(job.state(), v1::JOB_STATE_SUCCEEDED);
      EXPECT_TRUE(job.result_file().empty()) << job.result_file();
    } else {
      EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.id();
    }
  }
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
}  // namespace sorter::testing
