// Who is calling. Every SorterService handler asks TenantOf() and passes the answer to the
// job store, which scopes every read and write to it (another tenant's job is NOT_FOUND).
#pragma once

#include <grpcpp/server_context.h>

#include <string>

namespace sorter::server {

// The tenant of the call. For now every caller is "local": bearer-token auth mapped to
// tenants comes with the production-service work (DESIGN.md §6). Every call already goes
// through this function so that it is the only change then.
std::string TenantOf(const grpc::ServerContext& context);

}  // namespace sorter::server
