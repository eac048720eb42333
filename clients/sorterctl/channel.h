// The channel to the sorter service: plaintext by default, TLS and a bearer token when the
// server asks for them (README "Authentication and tenants"; rpc/client_channel.h).
#pragma once

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "rpc/client_channel.h"

namespace sorter::cli {

// A channel to options.target. UNAVAILABLE is retried a few times with backoff by gRPC
// itself; every SorterService RPC is safe to repeat (CreateJob through request_id).
// False with a message naming the flag when a TLS file cannot be used.
bool MakeChannel(const rpc::ClientChannelOptions& options, std::shared_ptr<grpc::Channel>* channel,
                 std::string* error);

}  // namespace sorter::cli
