// The channel to the sorter service.
#pragma once

#include <grpcpp/channel.h>

#include <memory>
#include <string>

namespace sorter::cli {

// An insecure channel to HOST:PORT. UNAVAILABLE is retried a few times with backoff by
// gRPC itself; every SorterService RPC is safe to repeat (CreateJob through request_id).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target);

}  // namespace sorter::cli
