#include "server/tenant.h"

#include <cctype>

namespace sorter::server {
namespace {

bool StartsWithBearer(const std::string& value) {
  static const char kScheme[] = "bearer ";  // the auth scheme is case-insensitive (RFC 7235)
  if (value.size() < sizeof kScheme - 1) return false;
  for (size_t i = 0; i < sizeof kScheme - 1; ++i) {
    if (std::tolower(static_cast<unsigned char>(value[i])) != kScheme[i]) return false;
  }
  return true;
}

}  // namespace

std::string BearerTokenOf(const grpc::ServerContext& context) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) return "";
  std::string value(it->second.data(), it->second.size());
  if (!StartsWithBearer(value)) return "";
  value.erase(0, 7);
  while (!value.empty() && value.front() == ' ') value.erase(0, 1);
  while (!value.empty() && value.back() == ' ') value.pop_back();
  return value;
}

grpc::Status TenantOf(const AuthConfig* auth, const grpc::ServerContext& context, Tenant* tenant) {
  if (auth == nullptr) {
    tenant->name = kLocalTenant;
    tenant->quotas.Clear();
    return grpc::Status::OK;
  }
  const std::string token = BearerTokenOf(context);
  if (token.empty()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this server requires a bearer token: send the metadata \"authorization: Bearer <token>\" "
                        "(sorterctl --token or SORTER_TOKEN)");
  }
  const v1::TenantConfig* found = auth->TenantForToken(token);
  if (found == nullptr) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the bearer token is not valid for this server");
  }
  tenant->name = found->name();
  tenant->quotas = found->quotas();
  return grpc::Status::OK;
}

grpc::Status CheckWorker(const AuthConfig* auth, const grpc::ServerContext& context) {
  if (auth == nullptr) return grpc::Status::OK;
  const std::string token = BearerTokenOf(context);
  if (token.empty()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "WorkerService requires a worker token: send \"authorization: Bearer <token>\" "
                        "(sorter-worker --token or SORTER_WORKER_TOKEN)");
  }
  if (!auth->IsWorkerToken(token)) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the bearer token is not a valid worker token for this server");
  }
  return grpc::Status::OK;
}

}  // namespace sorter::server
