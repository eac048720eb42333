// gRPC server setup shared by sorterd and the in-process servers of tests/server, so that
// tests exercise the same options as production.
#pragma once

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>
#include <grpcpp/server_builder.h>

#include <memory>
#include <string>

#include "storage/status.h"

namespace sorter::server {

// Requests up to this size reach the handlers (sorterd --max-request-bytes). It is well
// above the largest valid request, so an oversized list (10^6 belt velocities, ~8 MB) is
// refused by validation with INVALID_ARGUMENT naming the field; a larger request is refused
// by the transport with RESOURCE_EXHAUSTED before any handler runs.
inline constexpr int kMaxReceiveMessageBytes = 16 << 20;

// Process-wide, before the first ServerBuilder: the standard health service
// (grpc.health.v1) and server reflection (v1alpha in gRPC 1.51, STACK.md §2). Also links
// the generated health descriptors in, so that reflection can describe the built-in health
// service (STACK.md §7 pitfall 3). Idempotent.
void InitGrpcServerPlugins();

// Per-builder options: message size limit, no SO_REUSEPORT.
void ConfigureServerBuilder(grpc::ServerBuilder* builder, int max_receive_bytes = kMaxReceiveMessageBytes);

// TLS of the gRPC port (sorterd --tls-cert/--tls-key/--tls-client-ca; DESIGN.md §6).
struct ServerTlsFiles {
  std::string cert;       // PEM certificate chain; "" = plaintext
  std::string key;        // PEM private key of cert
  std::string client_ca;  // PEM CA bundle: when given, clients must present a certificate it signed
};

// Plaintext credentials when files.cert is empty, else TLS ones; an error names the flag.
Status MakeServerCredentials(const ServerTlsFiles& files, std::shared_ptr<grpc::ServerCredentials>* out);

// Health status of the whole server ("") and of each sorter.v1 service.
void SetServing(grpc::Server* server, bool serving);

}  // namespace sorter::server
