#include "server/server_setup.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <mutex>

#include "grpc/health/v1/health.pb.h"
#include "rpc/client_channel.h"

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

void ConfigureServerBuilder(grpc::ServerBuilder* builder, int max_receive_bytes) {
  builder->SetMaxReceiveMessageSize(max_receive_bytes);
  // gRPC sets SO_REUSEPORT by default on Linux, so a second sorterd on the same port would
  // start and silently share the connections. Make it fail to bind instead.
  builder->AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
}

namespace {

Status ReadPem(const std::string& flag, const std::string& path, std::string* out) {
  std::string error;
  return rpc::ReadPemFile(flag, path, out, &error) ? Status::Ok() : Status::InvalidArgument(error);
}

}  // namespace

Status MakeServerCredentials(const ServerTlsFiles& files, std::shared_ptr<grpc::ServerCredentials>* out) {
  if (files.cert.empty() != files.key.empty()) {
    return Status::InvalidArgument("--tls-cert and --tls-key: give both or neither");
  }
  if (files.cert.empty()) {
    if (!files.client_ca.empty()) return Status::InvalidArgument("--tls-client-ca: needs --tls-cert and --tls-key");
    *out = grpc::InsecureServerCredentials();
    return Status::Ok();
  }
  grpc::SslServerCredentialsOptions ssl(files.client_ca.empty()
                                            ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  if (Status s = ReadPem("--tls-cert", files.cert, &pair.cert_chain); !s.ok()) return s;
  if (Status s = ReadPem("--tls-key", files.key, &pair.private_key); !s.ok()) return s;
  ssl.pem_key_cert_pairs.push_back(pair);
  if (!files.client_ca.empty()) {
    if (Status s = ReadPem("--tls-client-ca", files.client_ca, &ssl.pem_root_certs); !s.ok()) return s;
  }
  *out = grpc::SslServerCredentials(ssl);
  return Status::Ok();
}

void SetServing(grpc::Server* server, bool serving) {
  grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
  if (health == nullptr) return;
  health->SetServingStatus(serving);
  health->SetServingStatus("sorter.v1.SorterService", serving);
  health->SetServingStatus("sorter.v1.WorkerService", serving);
  health->SetServingStatus("sorter.v1.CheckpointService", serving);
}

}  // namespace sorter::server
