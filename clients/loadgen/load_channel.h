// Channels of sorter-loadgen: each one its own TCP connection (a local subchannel pool),
// so that N "clients" are N connections as N separate processes would be.
#pragma once

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "rpc/client_channel.h"

namespace sorter::loadgen {

// False with a message naming the option when a TLS file cannot be used.
bool MakeLoadChannel(const rpc::ClientChannelOptions& options, std::shared_ptr<grpc::Channel>* channel,
                     std::string* error);

// Waits until the channel is connected (or `seconds` pass); false with a message then.
bool WaitConnected(grpc::Channel* channel, int seconds, std::string* error);

}  // namespace sorter::loadgen
