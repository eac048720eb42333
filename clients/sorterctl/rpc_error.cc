#include "clients/sorterctl/rpc_error.h"

#include <array>

namespace sorter::cli {

std::string StatusCodeName(int code) {
  static constexpr std::array<std::string_view, 17> kNames = {
      "OK",        "CANCELLED",          "UNKNOWN",        "INVALID_ARGUMENT",    "DEADLINE_EXCEEDED",
      "NOT_FOUND", "ALREADY_EXISTS",     "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
      "ABORTED",   "OUT_OF_RANGE",       "UNIMPLEMENTED",  "INTERNAL",            "UNAVAILABLE",
      "DATA_LOSS", "UNAUTHENTICATED"};
  if (code >= 0 && static_cast<std::size_t>(code) < kNames.size()) return std::string(kNames[code]);
  return "CODE_" + std::to_string(code);
}

int ExitCodeForStatus(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return exit_code::kOk;
    case grpc::StatusCode::INVALID_ARGUMENT:
      return exit_code::kUsage;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return exit_code::kTransport;
    default:
      return exit_code::kFailed;
  }
}

int ReportRpcError(std::ostream& err, std::string_view rpc, const grpc::Status& status) {
  err << "sorterctl: " << rpc << ": " << StatusCodeName(status.error_code()) << ": " << status.error_message()
      << '\n';
  return ExitCodeForStatus(status.error_code());
}

}  // namespace sorter::cli
