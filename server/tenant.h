// Who is calling (DESIGN.md §6). Every SorterService handler asks TenantOf() and passes the
// tenant's name to the job store, which scopes every read and write to it (another
// tenant's job is NOT_FOUND); every WorkerService handler asks CheckWorker().
//
// Two modes, chosen once at start:
//  - no AuthConfig (sorterd without --auth-config): a single-user local install. Every
//    caller is tenant "local", without quotas, and no token is asked for.
//  - with an AuthConfig: the call's `authorization: Bearer <token>` metadata names the
//    tenant (or, for WorkerService, must be a worker token). A missing or unknown token is
//    UNAUTHENTICATED, and the message never says whether a tenant or token exists.
#pragma once

#include <grpcpp/server_context.h>

#include <string>

#include "server/auth_config.h"
#include "sorter/v1/auth.pb.h"

namespace sorter::server {

// The tenant name every caller has when auth is off.
inline constexpr const char* kLocalTenant = "local";

struct Tenant {
  std::string name;
  v1::TenantQuotas quotas;  // all 0 = no limits
};

// The bearer token of the call ("" when there is none or the header is not "Bearer ...").
std::string BearerTokenOf(const grpc::ServerContext& context);

// The calling tenant. `auth` null = auth off (tenant "local").
grpc::Status TenantOf(const AuthConfig* auth, const grpc::ServerContext& context, Tenant* tenant);

// OK when auth is off or the call carries a worker token; UNAUTHENTICATED otherwise.
grpc::Status CheckWorker(const AuthConfig* auth, const grpc::ServerContext& context);

}  // namespace sorter::server
