#include "clients/sorterctl/rpc_error.h"

#include <gtest/gtest.h>

#include <sstream>

namespace sorter::cli {
namespace {

TEST(RpcError, ExitCodes) {
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::OK), 0);
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::INVALID_ARGUMENT), 2);
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::NOT_FOUND), 1);
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::FAILED_PRECONDITION), 1);
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::UNAVAILABLE), 4);
  EXPECT_EQ(ExitCodeForStatus(grpc::StatusCode::DEADLINE_EXCEEDED), 4);
}

TEST(RpcError, CodeNames) {
  EXPECT_EQ(StatusCodeName(0), "OK");
  EXPECT_EQ(StatusCodeName(9), "FAILED_PRECONDITION");
  EXPECT_EQ(StatusCodeName(16), "UNAUTHENTICATED");
  EXPECT_EQ(StatusCodeName(42), "CODE_42");
  EXPECT_EQ(StatusCodeName(-1), "CODE_-1");
}

TEST(RpcError, ReportLine) {
  std::ostringstream err;
  const int rc = ReportRpcError(err, "CreateJob",
                                grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                             "scenario.adjustment.belt_velocities[3]: 12 is outside (0, 10]"));
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(err.str(),
            "sorterctl: CreateJob: INVALID_ARGUMENT: scenario.adjustment.belt_velocities[3]: 12 is outside (0, 10]\n");
}

}  // namespace
}  // namespace sorter::cli
