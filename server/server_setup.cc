#include "server/server_setup.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <mutex>

#include "grpc/health/v1/health.pb.h"

namespace sorter::server {

void InitGrpcServerPlugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    // The built-in health service registers no protobuf descriptors; the generated ones do,
    // and this reference keeps the linker from dropping their static object.
    (void)grpc::health::v1::HealthCheckRequest::descriptor();
  });
}

void ConfigureServerBuilder(grpc::ServerBuilder* builder) {
  builder->SetMaxReceiveMessageSize(kMaxReceiveMessageBytes);
  // gRPC sets SO_REUSEPORT by default on Linux, so a second sorterd on the same port would
  // start and silently share the connections. Make it fail to bind instead.
  builder->AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
}

void SetServing(grpc::Server* server, bool serving) {
  grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
  if (health == nullptr) return;
  health->SetServingStatus(serving);
  health->SetServingStatus("sorter.v1.SorterService", serving);
  health->SetServingStatus("sorter.v1.WorkerService", serving);
}

}  // namespace sorter::server
