// Exit codes of sorterctl and how RPC errors are reported.
#pragma once

#include <grpcpp/support/status.h>

#include <ostream>
#include <string>
#include <string_view>

namespace sorter::cli {

namespace exit_code {
inline constexpr int kOk = 0;         // done; a watched job SUCCEEDED
inline constexpr int kFailed = 1;     // a watched job FAILED; any other RPC error
inline constexpr int kUsage = 2;      // bad command line or scenario file; INVALID_ARGUMENT
inline constexpr int kCancelled = 3;  // a watched job was CANCELLED
inline constexpr int kTransport = 4;  // UNAVAILABLE, DEADLINE_EXCEEDED
}  // namespace exit_code

// "NOT_FOUND" for 5; gRPC and google.rpc.Code share the numbering. "CODE_<n>" if unknown.
std::string StatusCodeName(int code);

int ExitCodeForStatus(grpc::StatusCode code);

// Prints "sorterctl: <rpc>: <STATUS_CODE_NAME>: <message>" and returns the exit code.
int ReportRpcError(std::ostream& err, std::string_view rpc, const grpc::Status& status);

}  // namespace sorter::cli
