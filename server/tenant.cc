#include "server/tenant.h"

namespace sorter::server {

std::string TenantOf(const grpc::ServerContext& /*context*/) { return "local"; }

}  // namespace sorter::server
