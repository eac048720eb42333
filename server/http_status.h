// The HTTP face of gRPC status codes, for the JSON API (http_api.h). Each canonical code
// maps to the HTTP status Google's own REST transcoding uses (google/rpc/code.proto), so
// a dashboard sees 404 where a gRPC client sees NOT_FOUND, and an error body of the
// google.rpc.Status JSON shape that Google APIs return:
//   {"error": {"code": 404, "status": "NOT_FOUND", "message": "..."}}
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>

namespace sorter::server {

// 200 for OK; e.g. 400 INVALID_ARGUMENT / FAILED_PRECONDITION / OUT_OF_RANGE, 401
// UNAUTHENTICATED, 403 PERMISSION_DENIED, 404 NOT_FOUND, 409 ALREADY_EXISTS / ABORTED,
// 429 RESOURCE_EXHAUSTED, 499 CANCELLED, 501 UNIMPLEMENTED, 503 UNAVAILABLE, 504
// DEADLINE_EXCEEDED, 500 for the rest.
int HttpStatusOf(grpc::StatusCode code);

// "NOT_FOUND", ... (the google.rpc.Code enum names).
std::string_view CodeName(grpc::StatusCode code);

// The error body above for a non-OK status.
std::string ErrorJson(const grpc::Status& status);

// `text` as a JSON string literal, quotes included (RFC 8259 escapes; bytes >= 0x80 are
// passed through, so UTF-8 stays UTF-8).
std::string JsonQuote(std::string_view text);

}  // namespace sorter::server
