#include "clients/sorterctl/channel.h"

#include <grpcpp/support/channel_arguments.h>

namespace sorter::cli {
namespace {

constexpr const char* kServiceConfig = R"json({
  "methodConfig": [{
    "name": [{"service": "sorter.v1.SorterService"}],
    "retryPolicy": {
      "maxAttempts": 4,
      "initialBackoff": "0.25s",
      "maxBackoff": "2s",
      "backoffMultiplier": 2,
      "retryableStatusCodes": ["UNAVAILABLE"]
    }
  }]
})json";

}  // namespace

bool MakeChannel(const rpc::ClientChannelOptions& options, std::shared_ptr<grpc::Channel>* channel,
                 std::string* error) {
  grpc::ChannelArguments args;
  args.SetServiceConfigJSON(kServiceConfig);
  return rpc::MakeClientChannel(options, args, channel, error);
}

}  // namespace sorter::cli
