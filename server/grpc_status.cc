#include "server/grpc_status.h"

namespace sorter::server {

grpc::StatusCode ToGrpcCode(Status::Code code) {
  switch (code) {
    case Status::Code::kOk: return grpc::StatusCode::OK;
    case Status::Code::kInvalidArgument: return grpc::StatusCode::INVALID_ARGUMENT;
    case Status::Code::kNotFound: return grpc::StatusCode::NOT_FOUND;
    case Status::Code::kAlreadyExists: return grpc::StatusCode::ALREADY_EXISTS;
    case Status::Code::kFailedPrecondition: return grpc::StatusCode::FAILED_PRECONDITION;
    case Status::Code::kResourceExhausted: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case Status::Code::kCorruption: return grpc::StatusCode::DATA_LOSS;
    case Status::Code::kIoError: return grpc::StatusCode::UNAVAILABLE;
    case Status::Code::kUnavailable: return grpc::StatusCode::UNAVAILABLE;
    case Status::Code::kCancelled: return grpc::StatusCode::CANCELLED;
    case Status::Code::kInternal: return grpc::StatusCode::INTERNAL;
  }
  return grpc::StatusCode::UNKNOWN;
}

grpc::Status ToGrpcStatus(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(ToGrpcCode(status.code()), status.message());
}

Status::Code FromGrpcCode(int google_rpc_code) {
  switch (static_cast<grpc::StatusCode>(google_rpc_code)) {
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE: return Status::Code::kInvalidArgument;
    case grpc::StatusCode::NOT_FOUND: return Status::Code::kNotFound;
    case grpc::StatusCode::ALREADY_EXISTS: return Status::Code::kAlreadyExists;
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::UNIMPLEMENTED: return Status::Code::kFailedPrecondition;
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return Status::Code::kResourceExhausted;
    case grpc::StatusCode::DATA_LOSS: return Status::Code::kCorruption;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
    case grpc::StatusCode::ABORTED: return Status::Code::kUnavailable;
    case grpc::StatusCode::CANCELLED: return Status::Code::kCancelled;
    default: return Status::Code::kInternal;  // OK (a failure without a code), UNKNOWN, ...
  }
}

}  // namespace sorter::server
