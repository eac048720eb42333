#include "clients/loadgen/load_channel.h"

#include <grpc/grpc.h>
#include <grpcpp/support/channel_arguments.h>

#include <chrono>

namespace sorter::loadgen {

bool MakeLoadChannel(const rpc::ClientChannelOptions& options, std::shared_ptr<grpc::Channel>* channel,
                     std::string* error) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetMaxReceiveMessageSize(-1);
  return rpc::MakeClientChannel(options, args, channel, error);
}

bool WaitConnected(grpc::Channel* channel, int seconds, std::string* error) {
  const auto deadline = std::chrono::system_clock::now() + std::chrono::seconds(seconds);
  if (channel->WaitForConnected(deadline)) return true;
  *error = "cannot connect to the server within " + std::to_string(seconds) + " s";
  return false;
}

}  // namespace sorter::loadgen
