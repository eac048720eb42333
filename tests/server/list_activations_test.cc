// ListActivations over real gRPC (the in-process server of test_server.h): a SUCCEEDED
// sorting job whose result file holds a nozzle log of 25,000 rows is paged through whole,
// with and without a nozzle filter, every row exactly once and in order; the request's
// errors carry the documented codes; GetResults leaves the log out.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "server/activation_paging.h"
#include "server/clock.h"
#include "storage/nozzle_log_file.h"
#include "storage/result_tables.h"
#include "tests/server/test_server.h"

namespace sorter::server::test {
namespace {

constexpr int kNozzles = 32;
constexpr int64_t kRows = 25000;

// Row i: nozzle (i * 5) mod 32 except that nozzle 31 is never used, so a filter on it
// finds nothing; every field a function of i.
v1::NozzleLogRow LogRow(int64_t i) {
  v1::NozzleLogRow row;
  const int nozzle = static_cast<int>((i * 5) % kNozzles);
  row.set_nozzle(nozzle == 31 ? 30 : nozzle);
  row.set_particle(static_cast<uint32_t>(i));
  row.set_issued_at(1e-4 * static_cast<double>(i));
  row.set_requested_start(1e-4 * static_cast<double>(i) + 0.02);
  row.set_requested_end(1e-4 * static_cast<double>(i) + 0.0244);
  row.set_effective_start(1e-4 * static_cast<double>(i) + 0.02);
  row.set_effective_end(1e-4 * static_cast<double>(i) + 0.0244);
  row.set_narrowed(i % 7 == 0);
  row.set_blocked(i % 13 == 0);
  return row;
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

// Leases the only queued job and completes it with `results` (and a log of `rows` rows
// when it is a sorting result) as its result file.
void Complete(TestServer& server, const v1::Job& job, const std::string& kind, const v1::Results& results,
              int64_t rows) {
  std::optional<storage::JobRecord> leased;
  ASSERT_OK(server.store()->LeaseNext("w1", 60'000'000, NowMicros(), &leased));
  ASSERT_TRUE(leased.has_value());
  ASSERT_EQ(leased->id, job.id());
  const std::string name = job.id() + ".h5";
  const std::string path = server.results_dir() + "/" + name;
  if (kind == "sorting") {
    ASSERT_OK(storage::WriteResultFile(path + ".staged", job.id(), kind, "{}", results));
    storage::NozzleLogWriter writer;
    ASSERT_OK(writer.Open(path + ".staged", kNozzles));
    storage::NozzleLogRows block;
    for (int64_t i = 0; i < rows; ++i) {
      *block.Add() = LogRow(i);
      if (block.size() == 4096 || i + 1 == rows) {
        ASSERT_OK(writer.Append(block));
        block.Clear();
      }
    }
    ASSERT_OK(writer.Publish(path));
  } else {
    ASSERT_OK(storage::WriteResultFile(path, job.id(), kind, "{}", results));
  }
  ASSERT_OK(server.store()->Complete(job.id(), leased->lease_token, name, NowMicros()));
}

v1::Results SortingResults(int64_t rows) {
  v1::Results r;
  v1::SortingSummaryRow* s = r.mutable_sorting()->add_summary();
  s->set_model("tracking");
  s->set_activations(rows);
  r.mutable_sorting()->set_nozzle_log_rows(rows);
  return r;
}

grpc::Status List(TestServer& server, const std::string& job, int page_size, const std::string& token,
                  std::optional<int> nozzle, v1::ListActivationsResponse* out) {
  grpc::ClientContext ctx;
  v1::ListActivationsRequest req;
  req.set_job(job);
  req.set_page_size(page_size);
  req.set_page_token(token);
  if (nozzle) req.set_nozzle(*nozzle);
  *out = v1::ListActivationsResponse();
  return server.sorter().ListActivations(&ctx, req, out);
}

// Follows next_page_token to the end; returns every row.
std::vector<v1::NozzleLogRow> ListAll(TestServer& server, const std::string& job, int page_size,
                                      std::optional<int> nozzle, int* pages, int64_t* total) {
  std::vector<v1::NozzleLogRow> rows;
  std::string token;
  *pages = 0;
  do {
    v1::ListActivationsResponse page;
    const grpc::Status s = List(server, job, page_size, token, nozzle, &page);
    EXPECT_TRUE(s.ok()) << s.error_message();
    if (!s.ok()) break;
    rows.insert(rows.end(), page.rows().begin(), page.rows().end());
    *total = page.total_rows();
    token = page.next_page_token();
    ++*pages;
  } while (!token.empty() && *pages < 1000);
  return rows;
}

class ListActivations : public ::testing::Test {
 protected:
  void SetUp() override {
    job_ = server_.Create(SortingSpec());
    ASSERT_EQ(job_.run_kind(), "sorting");
    Complete(server_, job_, "sorting", SortingResults(kRows), kRows);
  }
  TestServer server_;
  v1::Job job_;
};

TEST_F(ListActivations, PagesThroughTheWholeLogInOrder) {
  int pages = 0;
  int64_t total = 0;
  const std::vector<v1::NozzleLogRow> rows = ListAll(server_, job_.name(), 10000, std::nullopt, &pages, &total);
  EXPECT_EQ(pages, 3);  // 10000 + 10000 + 5000, no empty page after the last
  EXPECT_EQ(total, kRows);
  ASSERT_EQ(static_cast<int64_t>(rows.size()), kRows);
  for (int64_t i = 0; i < kRows; ++i) {
    ASSERT_EQ(rows[static_cast<size_t>(i)].SerializeAsString(), LogRow(i).SerializeAsString()) << "row " << i;
  }
  // page_size 0 is 1000 rows; the id works without "jobs/" too.
  v1::ListActivationsResponse page;
  ASSERT_GRPC_OK(List(server_, job_.id(), 0, "", std::nullopt, &page));
  EXPECT_EQ(page.rows_size(), kDefaultActivationPageSize);
  EXPECT_FALSE(page.next_page_token().empty());
}

TEST_F(ListActivations, NozzleFilterReturnsExactlyThatNozzlesRows) {
  for (int nozzle : {0, 30, 31, 40}) {
    SCOPED_TRACE(nozzle);
    int64_t expected = 0;
    for (int64_t i = 0; i < kRows; ++i) expected += LogRow(i).nozzle() == nozzle;
    int pages = 0;
    int64_t total = -1;
    const std::vector<v1::NozzleLogRow> rows = ListAll(server_, job_.name(), 333, nozzle, &pages, &total);
    EXPECT_EQ(total, expected);
    ASSERT_EQ(static_cast<int64_t>(rows.size()), expected);
    // Full pages and one short (or empty, when nothing matches) last page.
    EXPECT_EQ(pages, std::max<int64_t>(1, (expected + 332) / 333));
    int64_t last = -1;
    for (const v1::NozzleLogRow& row : rows) {
      ASSERT_EQ(row.nozzle(), nozzle);
      ASSERT_GT(static_cast<int64_t>(row.particle()), last);  // particle = row index: in order, once
      ASSERT_EQ(row.SerializeAsString(), LogRow(row.particle()).SerializeAsString());
      last = row.particle();
    }
  }
}

TEST_F(ListActivations, RequestErrorsHaveTheDocumentedCodes) {
  v1::ListActivationsResponse page;
  EXPECT_EQ(List(server_, "", 10, "", std::nullopt, &page).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const grpc::Status big = List(server_, job_.id(), 10001, "", std::nullopt, &page);
  EXPECT_EQ(big.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(big.error_message(), "page_size: must be in [0, 10000] (0 = 1000), got 10001");
  EXPECT_EQ(List(server_, job_.id(), -1, "", std::nullopt, &page).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const grpc::Status negative = List(server_, job_.id(), 10, "", -2, &page);
  EXPECT_EQ(negative.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(negative.error_message().find("nozzle: must be >= 0"), std::string::npos);
  for (const std::string& token : {std::string("garbage"), std::string("a1:") + job_.id() + ":*:25001:0",
                                   std::string("a1:") + job_.id() + ":*:10:20", std::string("a1:jdead:*:0:0")}) {
    SCOPED_TRACE(token);
    const grpc::Status s = List(server_, job_.id(), 10, token, std::nullopt, &page);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message().rfind("page_token: ", 0), 0u) << s.error_message();
  }
  // A token is bound to its nozzle filter.
  ASSERT_GRPC_OK(List(server_, job_.id(), 10, "", 3, &page));
  const grpc::Status other = List(server_, job_.id(), 10, page.next_page_token(), 4, &page);
  EXPECT_EQ(other.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(other.error_message().find("another nozzle filter"), std::string::npos) << other.error_message();

  EXPECT_EQ(List(server_, "jobs/j0000000000000000", 10, "", std::nullopt, &page).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(ListActivations, OnlySucceededSortingJobsHaveALog) {
  v1::ListActivationsResponse page;
  // Another scenario than the fixture's succeeded job, or it would come from the result cache.
  v1::JobSpec other_spec = SortingSpec();
  other_spec.mutable_scenario()->set_name("another sorting run");
  const v1::Job queued = server_.Create(other_spec);
  const grpc::Status s = List(server_, queued.id(), 10, "", std::nullopt, &page);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("is JOB_STATE_QUEUED"), std::string::npos) << s.error_message();
  v1::Job cancelled;
  ASSERT_GRPC_OK(server_.Cancel(queued.id(), &cancelled));

  const v1::Job adjustment = server_.Create(MinimalSpec());
  v1::Results adjustment_results;
  adjustment_results.mutable_adjustment();
  Complete(server_, adjustment, "adjustment", adjustment_results, 0);
  const grpc::Status wrong_kind = List(server_, adjustment.id(), 10, "", std::nullopt, &page);
  EXPECT_EQ(wrong_kind.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(wrong_kind.error_message().find("only sorting jobs have a nozzle log"), std::string::npos);
}

TEST_F(ListActivations, GetResultsLeavesTheLogOut) {
  grpc::ClientContext ctx;
  v1::GetResultsRequest req;
  req.set_id(job_.id());
  v1::Results results;
  ASSERT_GRPC_OK(server_.sorter().GetResults(&ctx, req, &results));
  ASSERT_TRUE(results.has_sorting());
  EXPECT_EQ(results.sorting().nozzle_log_rows(), kRows);
  EXPECT_EQ(results.sorting().summary(0).model(), "tracking");
  EXPECT_LT(results.ByteSizeLong(), 10000u);  // the 25,000 rows are not in it
}

}  // namespace
}  // namespace sorter::server::test
