#include "server/job_quotas.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "scenario/sweep_expansion.h"
#include "scenario/validation_checker.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

grpc::Status Exhausted(const std::string& quota, const Tenant& tenant, const std::string& limit,
                       const std::string& detail) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "quota " + quota + " of tenant " + tenant.name + ": limit " + limit + ", " + detail);
}

// One unit of the estimate against its server ceiling and tenant quota (and alias).
struct UnitCheck {
  const char* unit;          // for the message: "sphere-steps", "s simulated"
  double estimate;
  const char* ceiling_flag;  // "--max-job-sphere-steps"
  double ceiling;
  const char* quota;         // "max_job_sphere_steps"
  double quota_limit;
  const char* alias = nullptr;  // "max_particles"
  double alias_limit = 0;
};

std::string WithUnit(double v, const char* unit) { return Num(v) + " " + unit; }

// An estimate to three significant digits: it is no more precise than that.
std::string EstimateOf(const UnitCheck& u, const scenario::JobCost& cost) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", u.estimate);
  return std::string("this job's estimate is ") + buf + " " + u.unit + " (" + cost.ToString() + ")";
}

grpc::Status CheckCeiling(const UnitCheck& u, const scenario::JobCost& cost) {
  if (u.ceiling > 0 && u.estimate > u.ceiling) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        std::string("server limit ") + u.ceiling_flag + ": " + WithUnit(u.ceiling, u.unit) + ", " +
                            EstimateOf(u, cost));
  }
  return grpc::Status::OK;
}

grpc::Status CheckTenantQuota(const Tenant& tenant, const UnitCheck& u, const scenario::JobCost& cost) {
  // The smaller non-zero of the quota and its alias holds, named as the tenant wrote it.
  const char* name = u.quota;
  double limit = u.quota_limit;
  if (u.alias != nullptr && u.alias_limit > 0 && (limit <= 0 || u.alias_limit < limit)) {
    name = u.alias;
    limit = u.alias_limit;
  }
  if (limit > 0 && u.estimate > limit) return Exhausted(name, tenant, WithUnit(limit, u.unit), EstimateOf(u, cost));
  return grpc::Status::OK;
}

}  // namespace

grpc::Status CheckQuotas(const Tenant& tenant, const JobCeilings& ceilings, const scenario::JobCost& cost,
                         const v1::Scenario& scenario) {
  const v1::TenantQuotas& q = tenant.quotas;
  // Particles first: the unit a fill mass or a feed is easiest to read in.
  const UnitCheck checks[] = {
      {"particles at once", static_cast<double>(cost.peak_particles), "--max-job-peak-particles",
       static_cast<double>(ceilings.peak_particles), "max_job_peak_particles",
       static_cast<double>(q.max_job_peak_particles()), "max_particles", static_cast<double>(q.max_particles())},
      {"s simulated", cost.simulated_seconds, "--max-job-simulated-seconds", ceilings.simulated_seconds,
       "max_job_simulated_seconds", q.max_job_simulated_seconds(), "max_simulated_time", q.max_simulated_time()},
      {"sphere-steps", cost.sphere_steps, "--max-job-sphere-steps", ceilings.sphere_steps, "max_job_sphere_steps",
       q.max_job_sphere_steps()},
      {"flight steps", cost.flight_steps, "--max-job-flight-steps", ceilings.flight_steps, "max_job_flight_steps",
       q.max_job_flight_steps()},
      {"bytes of output", static_cast<double>(cost.output_bytes), "--max-job-output-bytes",
       static_cast<double>(ceilings.output_bytes), "max_job_output_bytes",
       static_cast<double>(q.max_job_output_bytes())},
  };

  // The tenant's own quotas first (the limit it can do something about), then the
  // server's ceilings, which hold for every tenant.
  for (const UnitCheck& u : checks) {
    if (grpc::Status s = CheckTenantQuota(tenant, u, cost); !s.ok()) return s;
  }
  for (const UnitCheck& u : checks) {
    if (grpc::Status s = CheckCeiling(u, cost); !s.ok()) return s;
  }
  if (scenario.has_sweep() && q.max_sweep_points() > 0) {
    const uint64_t points = scenario::AxesOf(scenario.sweep()).Points();
    if (points > static_cast<uint64_t>(q.max_sweep_points())) {
      return Exhausted("max_sweep_points", tenant, std::to_string(q.max_sweep_points()),
                       "this sweep has " + std::to_string(points) + " points");
    }
  }
  return grpc::Status::OK;
}

std::string MegaBytes(int64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

grpc::Status CheckStorageQuota(const Tenant& tenant, const StoredUse& use, int64_t adding, const std::string& what) {
  const int64_t limit = tenant.quotas.max_stored_bytes();
  const int64_t in_use = use.result_bytes + use.asset_bytes;
  if (limit <= 0 || in_use + adding <= limit) return grpc::Status::OK;
  return Exhausted("max_stored_bytes", tenant, MegaBytes(limit) + " stored",
                   "in use " + MegaBytes(in_use) + " (results " + MegaBytes(use.result_bytes) + ", assets " +
                       MegaBytes(use.asset_bytes) + "), " + what + " " + MegaBytes(adding) +
                       "; free space with DeleteResults (sorterctl delete-results ID)");
}

storage::LeaseLimits RunningJobLimits(const v1::AuthConfig& config) {
  storage::LeaseLimits limits;
  for (const v1::TenantConfig& t : config.tenants()) {
    if (t.quotas().max_running_jobs() > 0) limits.max_running_per_tenant[t.name()] = t.quotas().max_running_jobs();
  }
  return limits;
}

Status LoadRunningJobLimits(const std::string& auth_config_path, storage::LeaseLimits* out) {
  std::ifstream in(auth_config_path);
  if (!in) return Status::IoError("auth config " + auth_config_path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  v1::AuthConfig config;
  if (!google::protobuf::util::JsonStringToMessage(text.str(), &config).ok()) {
    return Status::InvalidArgument("auth config " + auth_config_path + ": not a sorter.v1.AuthConfig in JSON");
  }
  *out = RunningJobLimits(config);
  return Status::Ok();
}

}  // namespace sorter::server
