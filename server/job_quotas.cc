#include "server/job_quotas.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "engine/sorting/run/sorting_config.h"
#include "server/sweep_expansion.h"
#include "server/validation_checker.h"

namespace sorter::server {
namespace {

namespace pb = google::protobuf;

// The message in Scenario's `run` oneof, or null. Found by reflection so that run kinds
// added later are measured without a change here when they use the common field names.
const pb::Message* RunMessage(const v1::Scenario& scenario) {
  const pb::OneofDescriptor* run = scenario.GetDescriptor()->FindOneofByName("run");
  if (run == nullptr) return nullptr;
  const pb::FieldDescriptor* set = scenario.GetReflection()->GetOneofFieldDescriptor(scenario, run);
  if (set == nullptr || set->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) return nullptr;
  return &scenario.GetReflection()->GetMessage(scenario, set);
}

void MeasureRun(const pb::Message& run, JobSize* size) {
  const pb::Descriptor* d = run.GetDescriptor();
  const pb::Reflection* r = run.GetReflection();
  if (const pb::FieldDescriptor* f = d->FindFieldByName("particles"); f != nullptr && f->is_repeated()) {
    size->particles = r->FieldSize(run, f);
  }
  if (const pb::FieldDescriptor* f = d->FindFieldByName("duration");
      f != nullptr && !f->is_repeated() && f->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
    if (r->HasField(run, f)) {
      size->simulated_time = r->GetDouble(run, f);
    } else if (d->full_name() == "sorter.v1.SortingRun") {
      size->simulated_time = engine::sorting::SortingRunConfig{}.duration;
    }
  }
}

grpc::Status Exhausted(const std::string& quota, const Tenant& tenant, const std::string& limit,
                       const std::string& detail) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "quota " + quota + " of tenant " + tenant.name + ": limit " + limit + ", " + detail);
}

}  // namespace

JobSize SizeOfJob(const v1::Scenario& scenario) {
  JobSize size;
  if (scenario.has_sweep()) {
    size.sweep = true;
    const uint64_t points = AxesOf(scenario.sweep()).Points();
    size.points = static_cast<int64_t>(std::min<uint64_t>(points, std::numeric_limits<int64_t>::max()));
    MeasureRun(scenario.sweep().base(), &size);
    return size;
  }
  if (const pb::Message* run = RunMessage(scenario); run != nullptr) MeasureRun(*run, &size);
  return size;
}

grpc::Status CheckQuotas(const Tenant& tenant, const v1::Scenario& scenario) {
  const v1::TenantQuotas& q = tenant.quotas;
  const JobSize size = SizeOfJob(scenario);
  if (q.max_particles() > 0 && size.particles > q.max_particles()) {
    return Exhausted("max_particles", tenant, std::to_string(q.max_particles()),
                     "this job has " + std::to_string(size.particles) + " explicit particles");
  }
  if (q.max_simulated_time() > 0 && size.simulated_time > q.max_simulated_time()) {
    return Exhausted("max_simulated_time", tenant, Num(q.max_simulated_time()) + " s",
                     "this job simulates " + Num(size.simulated_time) + " s");
  }
  if (q.max_sweep_points() > 0 && size.sweep && size.points > q.max_sweep_points()) {
    return Exhausted("max_sweep_points", tenant, std::to_string(q.max_sweep_points()),
                     "this sweep has " + std::to_string(size.points) + " points");
  }
  return grpc::Status::OK;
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
