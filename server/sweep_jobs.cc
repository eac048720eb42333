#include "server/sweep_jobs.h"

#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <ctime>
#include <utility>

#include "rpc/structured_log.h"
#include "server/clock.h"
#include "server/job_convert.h"
#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"
#include "server/sweep_aggregation.h"
#include "scenario/sweep_expansion.h"
#include "storage/result_tables.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

// As SorterService: result file names come from our records but are joined to a folder.
bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos &&
         name.find('\0') == std::string::npos;
}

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

void LogError(const std::string& what, const Status& s) {
  rpc::Log(rpc::LogLevel::kError, "sweep_error", {{"what", what}, {"error", s.ToString()}});
}

}  // namespace

SweepJobs::SweepJobs(storage::JobStore* store, JobEvents* events, SweepJobsOptions options)
    : store_(store), events_(events), options_(std::move(options)) {}

std::string SweepJobs::TableFileName(const std::string& parent_id) { return parent_id + "-sweep.h5"; }

Status SweepJobs::Create(const std::string& tenant, const v1::CreateJobRequest& request, storage::JobRecord* out,
                         bool* created, int64_t max_queued_jobs) {
  storage::NewJob parent;
  parent.tenant = tenant;
  parent.request_id = request.request_id();
  parent.kind = RunKindOf(request.spec().scenario());
  parent.label = request.spec().label();
  parent.priority = request.spec().priority();
  parent.use_cache = !request.skip_cache();
  parent.max_queued_jobs = max_queued_jobs;
  const double max_wall_seconds = request.spec().max_wall_seconds();
  parent.max_wall_us = static_cast<int64_t>(max_wall_seconds * 1e6);
  if (!request.spec().SerializeToString(&parent.spec)) return Status::Internal("cannot serialize the job spec");

  // The base is stored once, in the parent's spec; a point's row holds only what is its
  // own (label, priority, limit: a spec without a scenario), and its whole spec is rebuilt
  // from the parent's when it is read (child_specs.h). The cache key is the whole point's.
  std::vector<storage::NewJob> rows;
  bool serialized = true;
  const Status expanded = ForEachSweepChild(
      request.spec(), options_.max_points, [&](const SweepPoint& /*point*/, const v1::JobSpec& child) {
        storage::NewJob& row = rows.emplace_back();
        row.tenant = tenant;
        row.kind = RunKindOf(child.scenario());
        row.label = child.label();
        row.priority = child.priority();
        // The sweep's limit is each point's: the points are what runs.
        row.max_wall_us = parent.max_wall_us;
        row.result_hash = ResultCacheKey(child.scenario(), options_.engine_version);
        v1::JobSpec own;
        own.set_label(child.label());
        own.set_priority(child.priority());
        own.set_max_wall_seconds(max_wall_seconds);
        serialized = serialized && own.SerializeToString(&row.spec);
      });
  if (!expanded.ok()) return expanded;
  if (!serialized) return Status::Internal("cannot serialize a child's job spec");
  if (Status s = store_->CreateWithChildren(parent, rows, NowMicros(), out, created); !s.ok()) return s;
  if (!*created) return Status::Ok();
  events_->Notify(out->id);
  // Every point from the cache: nothing will run, so aggregate now.
  if (out->progress.step_index == out->child_count) {
    bool finished = false;
    if (Status s = TryFinish(out->id, &finished); !s.ok()) LogError("finishing sweep " + out->id, s);
    if (finished) {
      if (Status s = store_->GetById(out->id, out); !s.ok()) return s;
    }
  }
  return Status::Ok();
}

void SweepJobs::OnRetried(const storage::JobRecord& job) {
  const std::string parent_id = job.child_count > 0 ? job.id : job.parent_id;
  if (parent_id.empty()) return;
  events_->Notify(parent_id);
  if (job.child_count > 0) {
    std::vector<storage::JobRecord> children;
    if (Status s = store_->ListChildren(parent_id, &children); !s.ok()) LogError("children of sweep " + parent_id, s);
    for (const storage::JobRecord& child : children) events_->Notify(child.id);
  }
  bool finished = false;
  if (Status s = TryFinish(parent_id, &finished); !s.ok()) LogError("finishing sweep " + parent_id, s);
}

void SweepJobs::OnJobFinished(const std::string& job_id) {
  storage::JobRecord record;
  if (Status s = store_->GetById(job_id, &record); !s.ok()) {
    LogError("job " + job_id, s);
    return;
  }
  if (record.parent_id.empty() || !storage::IsTerminal(record.state)) return;
  events_->Notify(record.parent_id);  // its progress changed
  bool finished = false;
  if (Status s = TryFinish(record.parent_id, &finished); !s.ok()) LogError("finishing sweep " + record.parent_id, s);
}

void SweepJobs::OnCancelRequested(const std::string& parent_id) {
  std::vector<storage::JobRecord> children;
  if (Status s = store_->ListChildren(parent_id, &children); !s.ok()) {
    LogError("children of sweep " + parent_id, s);
  }
  for (const storage::JobRecord& child : children) events_->Notify(child.id);
  bool finished = false;
  if (Status s = TryFinish(parent_id, &finished); !s.ok()) LogError("finishing sweep " + parent_id, s);
}

int SweepJobs::ResumeAll() {
  std::vector<std::string> ids;
  if (Status s = store_->ListFinishableParents(&ids); !s.ok()) {
    LogError("listing unfinished sweeps", s);
    return 0;
  }
  int done = 0;
  for (const std::string& id : ids) {
    bool finished = false;
    if (Status s = TryFinish(id, &finished); !s.ok()) {
      LogError("finishing sweep " + id, s);
      continue;
    }
    if (finished) ++done;
  }
  return done;
}

Status SweepJobs::TryFinish(const std::string& parent_id, bool* finished) {
  *finished = false;
  std::lock_guard lock(finish_mu_);
  storage::JobRecord parent;
  if (Status s = store_->GetById(parent_id, &parent); !s.ok()) return s;
  if (parent.child_count == 0 || storage::IsTerminal(parent.state)) return Status::Ok();
  // Every point that ends asks; only the last one reads the children (once per sweep).
  int64_t open = 0;
  if (Status s = store_->CountOpenChildren(parent_id, &open); !s.ok()) return s;
  if (open > 0) return Status::Ok();
  std::vector<storage::JobRecord> children;
  if (Status s = store_->ListChildren(parent_id, &children); !s.ok()) return s;
  for (const storage::JobRecord& child : children) {
    if (!storage::IsTerminal(child.state)) return Status::Ok();
  }
  return Finish(parent, children, finished);
}

Status SweepJobs::Finish(const storage::JobRecord& parent, const std::vector<storage::JobRecord>& children,
                         bool* finished) {
  const int64_t now = NowMicros();
  v1::JobSpec spec;
  if (!spec.ParseFromString(parent.spec) || !spec.scenario().has_sweep()) {
    // Nothing can ever aggregate this parent: end it rather than retry at every start.
    return store_->FinishParent(parent.id, storage::JobState::kFailed, static_cast<int>(Status::Code::kCorruption),
                                "the stored sweep spec does not parse", "", now, finished);
  }
  const std::vector<SweepPoint> points = ExpandSweepPoints(spec.scenario());

  std::function<Status(const std::string&, v1::Results*)> read = options_.read_result;
  if (!read) read = [](const std::string& path, v1::Results* out) { return storage::ReadResultFile(path, out); };
  std::vector<SweepChildResult> results;
  results.reserve(children.size());
  std::string git_commit;
  for (const storage::JobRecord& child : children) {
    SweepChildResult& r = results.emplace_back();
    r.record = child;
    if (child.state != storage::JobState::kSucceeded) continue;
    if (!IsPlainFileName(child.result_file)) {
      r.read_error = "unusable result file name";
      continue;
    }
    v1::Results child_results;
    Status s;
    try {  // as GetResults: the reader parses attribute text and may throw
      s = read(options_.results_dir + "/" + child.result_file, &child_results);
    } catch (const std::exception& e) {
      s = Status::Corruption(e.what());
    }
    if (!s.ok()) {
      r.read_error = s.message();
    } else if (!child_results.has_sorting()) {
      r.read_error = "the result holds no sorting tables";
    } else {
      r.result = std::move(*child_results.mutable_sorting());
      if (git_commit.empty()) git_commit = child_results.provenance().git_commit();
    }
  }
  const SweepAggregate aggregate = AggregateSweep(points, results, parent.cancel_requested);

  v1::Results table;
  *table.mutable_sweep() = aggregate.table;
  v1::Provenance* p = table.mutable_provenance();
  p->set_engine_version(options_.engine_version);
  p->set_git_commit(git_commit.empty() ? "unknown" : git_commit);
  p->set_seed(spec.scenario().has_seed() ? spec.scenario().seed() : DefaultScenarioSeed());
  p->set_threads(0);
  p->set_wall_time_seconds(parent.start_time_us > 0 ? static_cast<double>(now - parent.start_time_us) * 1e-6 : 0.0);
  p->set_created_utc(UtcNow());
  p->set_host(HostName());

  std::string json;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  if (!google::protobuf::util::MessageToJsonString(spec.scenario(), &json, print).ok()) json = "{}";

  storage::JobState state = aggregate.state;
  int error_code = aggregate.error_code;
  std::string message = aggregate.message;
  std::string file = TableFileName(parent.id);
  if (Status s = storage::WriteResultFile(options_.results_dir + "/" + file, parent.id, "sweep", json, table); !s.ok()) {
    // Retrying would most likely fail the same way at every start: end the sweep, say why.
    LogError("writing the table of sweep " + parent.id, s);
    state = storage::JobState::kFailed;
    error_code = static_cast<int>(s.code());
    message = "cannot write the sweep table: " + s.message() + (message.empty() ? "" : "; " + message);
    file.clear();
  }
  if (Status s = store_->FinishParent(parent.id, state, error_code, message, file, now, finished); !s.ok()) return s;
  if (*finished) {
    events_->Notify(parent.id);
    storage::JobRecord ended;
    if (store_->GetById(parent.id, &ended).ok()) ObserveJobEnd(ended);
    rpc::Log(rpc::LogLevel::kInfo, "sweep_finished", {{"job", parent.id}, {"state", storage::JobStateName(state)}});
  }
  return Status::Ok();
}

}  // namespace sorter::server
