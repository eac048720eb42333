// The gRPC -> HTTP status table (server/http_status.h), against google/rpc/code.proto's
// HTTP mapping, and the error body's exact text.
#include "server/http_status.h"

#include <gtest/gtest.h>

namespace sorter::server {
namespace {

TEST(HttpStatus, CanonicalCodesMapAsGoogleRestTranscodingDoes) {
  using C = grpc::StatusCode;
  const std::pair<C, int> table[] = {
      {C::OK, 200},           {C::CANCELLED, 499},          {C::UNKNOWN, 500},
      {C::INVALID_ARGUMENT, 400}, {C::DEADLINE_EXCEEDED, 504}, {C::NOT_FOUND, 404},
      {C::ALREADY_EXISTS, 409},   {C::PERMISSION_DENIED, 403}, {C::RESOURCE_EXHAUSTED, 429},
      {C::FAILED_PRECONDITION, 400}, {C::ABORTED, 409},      {C::OUT_OF_RANGE, 400},
      {C::UNIMPLEMENTED, 501},    {C::INTERNAL, 500},        {C::UNAVAILABLE, 503},
      {C::DATA_LOSS, 500},        {C::UNAUTHENTICATED, 401}};
  for (const auto& [code, http] : table) EXPECT_EQ(HttpStatusOf(code), http) << CodeName(code);
}

TEST(HttpStatus, ErrorBodyIsGoogleRpcShape) {
  EXPECT_EQ(ErrorJson(grpc::Status(grpc::StatusCode::NOT_FOUND, "no job \"x\"\n")),
            R"({"error":{"code":404,"status":"NOT_FOUND","message":"no job \"x\"\n"}})");
}

TEST(HttpStatus, JsonQuoteEscapesControlCharactersAndKeepsUtf8) {
  EXPECT_EQ(JsonQuote(std::string("a\\b\tc\x01") + "\xc3\xa9"), "\"a\\\\b\\tc\\u0001\xc3\xa9\"");
}

}  // namespace
}  // namespace sorter::server
