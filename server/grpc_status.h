// The service boundary between sorter::Status and gRPC status codes. Handlers return
// ToGrpcStatus(s) so that each storage/validation code reaches the client as the
// canonical gRPC code of the same meaning (DESIGN.md §3).
#pragma once

#include <grpcpp/support/status.h>

#include "storage/status.h"

namespace sorter::server {

// Corruption maps to DATA_LOSS; IoError to UNAVAILABLE (a failed SQLite/file operation
// changed nothing, so retrying is the right client reaction); the rest by name.
grpc::StatusCode ToGrpcCode(Status::Code code);
grpc::Status ToGrpcStatus(const Status& status);

// The inverse, for codes that arrive as google.rpc.Code numbers (JobError.code from a
// worker): the preimage of ToGrpcCode where there is one, otherwise the nearest meaning
// (OUT_OF_RANGE -> InvalidArgument, DEADLINE_EXCEEDED/ABORTED -> Unavailable, ...,
// anything unknown -> Internal). The job store records Status codes, so a worker's code
// round-trips exactly whenever it is in the image of ToGrpcCode.
Status::Code FromGrpcCode(int google_rpc_code);

}  // namespace sorter::server
