// End to end for the sorting run kind: scenarios/small_sorting.json through a real sorterd
// and sorter-worker (a real DEM run with the arrangement optimised after the warm-up, a
// few seconds), its progress carrying the partial rates, GetResults without the nozzle
// log, the log paged through ListActivations against the file on disk, and sorterctl's
// `results` and `activations`.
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
#include "storage/nozzle_log_file.h"
#include "storage/result_tables.h"

namespace sorter::testing {
namespace {

size_t CountLines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(EndToEndSorting, SmallRunThroughTheServiceAndItsNozzleLog) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/small_sorting.json");
  std::stringstream text;
  text << in.rdbuf();
  v1::CreateJobRequest create;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), create.mutable_spec()->mutable_scenario()).ok());

  const std::string data = MakeTempDir("sorter-e2e-sorting");
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(data, 1, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  v1::Job job, last;
  bool rates_in_progress = false;
  ASSERT_NO_FATAL_FAILURE(CreateAndWatchToSuccess(stub.get(), create, 120, &job, &last, [&](const v1::Job& update) {
    const std::string& detail = update.progress().detail();
    rates_in_progress = rates_in_progress || detail.find(" TNR ") != std::string::npos ||
                        detail.find(" TPR ") != std::string::npos;
  }));
  EXPECT_EQ(job.run_kind(), "sorting");
  EXPECT_TRUE(rates_in_progress) << "the engine's partial rates reach the job's progress; last: "
                                 << last.progress().detail();

  v1::Results served;
  ASSERT_NO_FATAL_FAILURE(GetJobResults(stub.get(), job.id(), &served));
  ASSERT_TRUE(served.has_sorting());
  const v1::SortingResult& so = served.sorting();
  ASSERT_EQ(so.summary_size(), 1);
  EXPECT_TRUE(so.summary(0).arrangement_optimised());
  EXPECT_GT(so.summary(0).inserted(), 0);
  EXPECT_GT(so.fates_size(), 0);
  EXPECT_FALSE(so.rate_series().empty());
  ASSERT_GT(so.nozzle_log_rows(), 0) << "a mixed feed with reject material commands nozzles";

  // The log over real gRPC, in small pages, against the file read directly.
  storage::NozzleLogReader file;
  ASSERT_TRUE(file.Open(served.result_path()).ok());
  ASSERT_EQ(file.rows(), so.nozzle_log_rows());
  storage::NozzleLogRows all;
  int64_t next = 0;
  ASSERT_TRUE(file.Read(0, static_cast<int>(file.rows()), -1, &all, &next).ok());
  v1::ListActivationsRequest list;
  list.set_job(job.name());
  list.set_page_size(17);
  int64_t seen = 0;
  while (true) {
    grpc::ClientContext ctx;
    v1::ListActivationsResponse page;
    const grpc::Status s = stub->ListActivations(&ctx, list, &page);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(page.total_rows(), file.rows());
    for (const v1::NozzleLogRow& row : page.rows()) {
      ASSERT_LT(seen, all.size());
      ASSERT_EQ(row.SerializeAsString(), all[static_cast<int>(seen)].SerializeAsString()) << "row " << seen;
      ++seen;
    }
    if (page.next_page_token().empty()) break;
    list.set_page_token(page.next_page_token());
  }
  EXPECT_EQ(seen, file.rows());

  // sorterctl: the tables, the rates CSV, the log as CSV (all and one nozzle).
  std::string out;
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", job.id()}, &out), 0) << out;
  EXPECT_NE(out.find("sorting summary"), std::string::npos) << out;
  EXPECT_NE(out.find("sorting rates"), std::string::npos) << out;
  EXPECT_NE(out.find("TNR"), std::string::npos) << out;
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "results", job.id(), "--format", "csv"}, &out), 0);
  EXPECT_EQ(out.rfind("particle_class,with_fate,", 0), 0u) << out;
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "activations", job.id(), "--format", "csv"}, &out),
            0)
      << out;
  EXPECT_EQ(CountLines(out), static_cast<size_t>(file.rows()) + 1) << out;
  std::string legacy;  // --csv, kept for scripts, prints the same
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "activations", job.id(), "--csv"}, &legacy), 0);
  EXPECT_EQ(legacy, out);
  const int nozzle = all[0].nozzle();
  int64_t of_nozzle = 0;
  for (const v1::NozzleLogRow& row : all) of_nozzle += row.nozzle() == nozzle;
  EXPECT_EQ(RunCommand({SORTERCTL_PATH, "--server", server.address(), "activations", job.id(), "--nozzle",
                        std::to_string(nozzle)},
                       &out),
            0)
      << out;
  EXPECT_NE(out.find(": " + std::to_string(of_nozzle) + " rows of nozzle " + std::to_string(nozzle)),
            std::string::npos)
      << out;
  EXPECT_EQ(CountLines(out), static_cast<size_t>(of_nozzle) + 2) << out;  // title, header, rows

  EXPECT_EQ(server.Stop(), 0);
  std::filesystem::remove_all(data);
}

}  // namespace
}  // namespace sorter::testing
