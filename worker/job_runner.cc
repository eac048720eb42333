#include "worker/job_runner.h"

#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <ctime>

#include "engine/core/version.h"
#include "storage/result_tables.h"
#include "scenario/compile.h"
#include "worker/run_common.h"
#include "worker/runners.h"

#ifndef SORTER_GIT_COMMIT
#define SORTER_GIT_COMMIT "unknown"
#endif

namespace sorter::worker {
namespace {

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

Status ToStatus(const engine::EngineError& e) {
  switch (e.kind) {
    case engine::EngineErrorKind::kNone: return Status::Ok();
    case engine::EngineErrorKind::kInvalidConfig: return Status::InvalidArgument(e.message);
    case engine::EngineErrorKind::kNumerical: return Status::FailedPrecondition(e.message);
    case engine::EngineErrorKind::kCancelled: return Status::Cancelled(e.message);
  }
  return Status::Internal(e.message);
}

void FillProvenance(uint64_t seed, int threads, double wall_time_seconds, v1::Provenance* p) {
  p->set_engine_version(engine::kEngineVersion);
  p->set_git_commit(SORTER_GIT_COMMIT);
  p->set_seed(seed);
  p->set_threads(threads);
  p->set_wall_time_seconds(wall_time_seconds);
  p->set_created_utc(UtcNow());
  p->set_host(HostName());
}

void FillJetProvenance(const engine::TwinJetConfig& jet, const std::string& grid_name, v1::Provenance* p) {
  const engine::JetSource source = engine::ResolveTwinJetSource(jet);
  p->set_jet_source(grid_name.empty() ? std::string(source.name) : "grid:" + grid_name);
  p->set_jet_exit_velocity(source.exit_velocity);
  p->set_jet_source_diameter(source.diameter);
  p->set_jet_momentum_flux_per_outlet(source.momentum_flux);
}

Status WriteRunResults(const RunRequest& request, const std::string& run_kind, const v1::Scenario& effective,
                       v1::Results* results) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = false;
  if (!google::protobuf::util::MessageToJsonString(effective, &json, options).ok()) {
    return Status::Internal("cannot print the scenario as JSON");
  }
  if (Status s = storage::WriteResultFile(request.output_path, request.job_id, run_kind, json, *results); !s.ok()) {
    return s;
  }
  const size_t slash = request.output_path.find_last_of('/');
  results->set_result_file(slash == std::string::npos ? request.output_path : request.output_path.substr(slash + 1));
  results->set_job("jobs/" + request.job_id);
  return Status::Ok();
}

Status RunScenario(const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results) {
  // The server never hands out a sweep's parent: its points run as sorting jobs. Refused
  // before the compiler would check all its points.
  const scenario::RunKind* kind = scenario::FindRunKind(scenario.run_case());
  if (kind != nullptr && kind->compile == nullptr) {
    return Status::InvalidArgument(request.scenario_path + "." + kind->field + ": a " + kind->name +
                                   " does not run on a worker; its points run as sorting jobs");
  }
  // The same compiler as the server's CreateJob (scenario/compile.h): what it refuses is
  // refused here with the same words, and the config is the one it priced.
  scenario::CompileOptions options;
  options.path = request.scenario_path;
  options.assets = request.assets;
  scenario::CompiledScenario job;
  if (Status s = scenario::CompileScenario(scenario, options, &job); !s.ok()) return s;
  const Runner run = FindRunner(*job.kind);
  if (run == nullptr) return Status::Internal(std::string("no runner for run kind ") + job.kind->name);
  return run(job.config, scenario, request, observer, results);
}

}  // namespace sorter::worker
