#include "worker/job_runner.h"

#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <chrono>
#include <ctime>

#include "engine/core/version.h"
#include "storage/result_tables.h"
#include "worker/result_convert.h"
#include "worker/scenario_convert.h"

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

Status ToStatus(const engine::EngineError& e) {
  switch (e.kind) {
    case engine::EngineErrorKind::kNone: return Status::Ok();
    case engine::EngineErrorKind::kInvalidConfig: return Status::InvalidArgument(e.message);
    case engine::EngineErrorKind::kNumerical: return Status::FailedPrecondition(e.message);
    case engine::EngineErrorKind::kCancelled: return Status::Cancelled(e.message);
  }
  return Status::Internal(e.message);
}

}  // namespace

Status RunScenario(const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                   v1::Results* results) {
  engine::AdjustmentStudyConfig config;
  std::string error;
  if (!ToAdjustmentStudyConfig(scenario, &config, &error)) return Status::InvalidArgument(error);
  if (config.threads == 0) config.threads = request.threads;

  engine::AdjustmentStudyResult study;
  if (Status s = ToStatus(engine::RunAdjustmentStudy(config, observer, &study)); !s.ok()) return s;

  v1::Results out;
  *out.mutable_adjustment() = ToAdjustmentResult(study);
  v1::Provenance* p = out.mutable_provenance();
  p->set_engine_version(engine::kEngineVersion);
  p->set_git_commit(SORTER_GIT_COMMIT);
  p->set_seed(config.seed);
  p->set_threads(study.threads);
  p->set_wall_time_seconds(study.wall_time_seconds);
  p->set_created_utc(UtcNow());
  p->set_host(HostName());

  // The file records the effective scenario: every default the run used is spelled out.
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = false;
  if (!google::protobuf::util::MessageToJsonString(FromAdjustmentStudyConfig(config, scenario), &json, options).ok()) {
    return Status::Internal("cannot print the scenario as JSON");
  }
  if (Status s = storage::WriteResultFile(request.output_path, request.job_id, "adjustment", json, out); !s.ok()) {
    return s;
  }
  const size_t slash = request.output_path.find_last_of('/');
  out.set_result_file(slash == std::string::npos ? request.output_path : request.output_path.substr(slash + 1));
  out.set_job("jobs/" + request.job_id);
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
