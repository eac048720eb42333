#include "server/sorter_service.h"

#include <google/protobuf/util/message_differencer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <utility>

#include "rpc/file_digest.h"
#include "rpc/structured_log.h"
#include "server/activation_paging.h"
#include "server/clock.h"
#include "server/grpc_status.h"
#include "server/job_convert.h"
#include "server/job_quotas.h"
#include "server/metrics.h"
#include "scenario/compile.h"
#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"
#include "server/tenant.h"
#include "storage/result_tables.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;
// How often a waiting WatchJob checks whether its client is still there.
constexpr std::chrono::milliseconds kCancelCheck(200);

grpc::Status InvalidId() { return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "id: required"); }

// The largest spec.max_wall_seconds accepted: 30 days.
constexpr double kMaxWallSeconds = 30 * 24 * 3600.0;

grpc::Status CheckMaxWallSeconds(const v1::JobSpec& spec) {
  const double v = spec.max_wall_seconds();
  if (std::isfinite(v) && v >= 0 && v <= kMaxWallSeconds) return grpc::Status::OK;
  char got[64];
  std::snprintf(got, sizeof got, "%g", v);
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                      std::string("spec.max_wall_seconds: must be in [0, 2592000] s (0 = the server's default), got ") +
                          got);
}

// What a watcher is told about: a change in any of these is sent, nothing else is.
bool WatchedFieldsDiffer(const v1::Job& a, const v1::Job& b) {
  using google::protobuf::util::MessageDifferencer;
  return a.state() != b.state() || a.stage() != b.stage() ||
         !MessageDifferencer::Equals(a.progress(), b.progress()) ||
         !MessageDifferencer::Equals(a.update_time(), b.update_time());
}

// A result_file comes from our own records, but it is joined to a directory path:
// refuse anything that could leave the results folder (DESIGN.md §6).
bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos &&
         name.find('\0') == std::string::npos;
}

// GetResults and ListActivations of a job whose files were removed (result_retention.h).
grpc::Status ResultsRemoved(const std::string& id, int64_t removed_us) {
  const std::time_t t = static_cast<std::time_t>(removed_us / 1'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                      "the results of job " + id + " were removed at " + when +
                          " (the server's result retention or DeleteResults); the job record stays");
}

// GetResults and GetResultFile: the job has a result file to read.
grpc::Status CheckResultsReadable(const std::string& id, const storage::JobRecord& record) {
  // A sweep keeps its table when some points failed or it was cancelled.
  const bool ended_sweep_with_table =
      record.child_count > 0 && storage::IsTerminal(record.state) && !record.result_file.empty();
  if (record.state != storage::JobState::kSucceeded && !ended_sweep_with_table) {
    const auto state = static_cast<v1::JobState>(static_cast<int>(record.state));
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "job " + id + " is " + v1::JobState_Name(state) + "; results exist once it SUCCEEDED");
  }
  if (record.results_removed_us != 0) return ResultsRemoved(id, record.results_removed_us);
  if (!IsPlainFileName(record.result_file)) {
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        "job " + id + " records an unusable result file name; refusing to read it");
  }
  return grpc::Status::OK;
}

// The files of a job GetResultFile may send: its result file and the snapshot companions
// of the same stem (worker/snapshot_output.h).
bool IsFileOfJob(const std::string& result_file, const std::string& name) {
  if (name == result_file) return true;
  const std::string stem = result_file.size() > 3 ? result_file.substr(0, result_file.size() - 3) : result_file;
  return name == stem + ".particles.h5" || name == stem + ".particles.xdmf";
}

std::string AbsolutePath(const std::string& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec);
  if (ec) return dir;
  return p.lexically_normal().string();
}

}  // namespace

SorterServiceImpl::SorterServiceImpl(storage::JobStore* store, JobEvents* events, SorterServiceOptions options)
    : store_(store),
      events_(events),
      options_(std::move(options)),
      results_dir_abs_(AbsolutePath(options_.results_dir)) {}

Status SorterServiceImpl::ApiJob(storage::JobRecord record, v1::Job* out) {
  if (Status s = child_specs_.Fill(&record); !s.ok()) return s;
  return ToApiJob(record, out);
}

grpc::Status SorterServiceImpl::CreateJob(grpc::ServerContext* ctx, const v1::CreateJobRequest* req, v1::Job* resp) {
  // Authenticate, then validate before anything touches the store: a bad request queues
  // nothing, and an unauthenticated caller learns nothing about its request.
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  // Checked, compiled and priced in one call, by the compiler the worker runs too
  // (scenario/compile.h); nothing is read from disk here.
  CompiledScenario compiled;
  if (Status s = CompileCreateJobRequest(*req, options_.assets, &compiled); !s.ok()) return ToGrpcStatus(s);
  const JobCost& cost = compiled.cost;
  // The assets it names must be the tenant's own uploads: a tenant names content it sent.
  for (const auto& [field, digest] : AssetsOf(req->spec().scenario())) {
    if (options_.asset_store == nullptr || !options_.asset_store->Has(tenant.name, digest)) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          field + ": " + digest + " is not an asset of tenant " + tenant.name +
                              " (upload the file first: sorterctl upload FILE)");
    }
  }
  if (grpc::Status s = CheckMaxWallSeconds(req->spec()); !s.ok()) return s;
  ServerMetrics& metrics = ServerMetrics::Global();
  storage::JobRecord record;
  // Idempotency before quotas: the job of a repeated request_id was accepted once and is
  // returned even if the tenant is at a quota now. The store answers repeats inside its
  // create transaction (atomically, also for two first requests racing each other), so
  // the request_id is looked up here only when a quota refuses: a separate read on every
  // create would queue behind the store's group commit and halve the create rate.
  if (grpc::Status quota = CheckQuotas(tenant, options_.ceilings, cost, req->spec().scenario()); !quota.ok()) {
    if (!req->request_id().empty()) {
      bool found = false;
      if (Status s = store_->GetByRequestId(tenant.name, req->request_id(), &record, &found); !s.ok()) {
        return ToGrpcStatus(s);
      }
      if (found) {
        metrics.CountCreate(false, false);
        return ToGrpcStatus(ApiJob(record, resp));
      }
    }
    return quota;
  }
  // Stored bytes after the cost: the job's expected output is what it would add.
  if (grpc::Status quota = CheckStorageQuota(tenant, StoredUseOf(tenant), cost.output_bytes,
                                             "this job's expected output adds");
      !quota.ok()) {
    return quota;
  }
  bool created = false;
  if (req->spec().scenario().has_sweep()) {
    if (options_.sweeps == nullptr) {
      return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "spec.scenario.sweep: this server does not run sweeps");
    }
    if (Status s = options_.sweeps->Create(tenant.name, *req, &record, &created, tenant.quotas.max_queued_jobs());
        !s.ok()) {
      return ToGrpcStatus(s);
    }
    // A sweep whose every point came from the cache is finished already.
    const bool all_cached = created && record.state == storage::JobState::kSucceeded;
    metrics.CountCreate(created && !all_cached, all_cached);
    if (created) {
      rpc::Log(rpc::LogLevel::kInfo, "job_created",
               {{"job", record.id},
                {"tenant", tenant.name},
                {"kind", record.kind},
                {"points", std::to_string(record.child_count)},
                {"cached_points", std::to_string(record.progress.step_index)},
                {"cost", cost.ToString()}});
    }
    return ToGrpcStatus(ApiJob(record, resp));
  }
  storage::NewJob job;
  job.tenant = tenant.name;
  job.request_id = req->request_id();
  job.kind = compiled.kind->name;
  job.label = req->spec().label();
  job.priority = req->spec().priority();
  job.max_wall_us = static_cast<int64_t>(req->spec().max_wall_seconds() * 1e6);
  job.result_hash = ResultCacheKey(req->spec().scenario(), options_.engine_version);
  job.use_cache = !req->skip_cache();
  job.max_queued_jobs = tenant.quotas.max_queued_jobs();
  if (!req->spec().SerializeToString(&job.spec)) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "cannot serialize the job spec");
  }
  if (Status s = store_->Create(job, NowMicros(), &record, &created); !s.ok()) return ToGrpcStatus(s);
  const bool cache_hit = created && !record.cached_from.empty();
  metrics.CountCreate(created && !cache_hit, cache_hit);
  if (created) {
    events_->Notify(record.id);
    if (cache_hit) {
      rpc::Log(rpc::LogLevel::kInfo, "job_cache_hit",
               {{"job", record.id}, {"tenant", tenant.name}, {"kind", record.kind}, {"cached_from", record.cached_from}});
    } else {
      rpc::Log(rpc::LogLevel::kInfo, "job_created",
               {{"job", record.id}, {"tenant", tenant.name}, {"kind", record.kind}, {"cost", cost.ToString()}});
    }
  }
  return ToGrpcStatus(ApiJob(record, resp));
}

grpc::Status SorterServiceImpl::GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::Job* resp) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  storage::JobRecord record;
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  return ToGrpcStatus(ApiJob(record, resp));
}

grpc::Status SorterServiceImpl::ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req,
                                         v1::ListJobsResponse* resp) {
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (req->page_size() < 0 || req->page_size() > kMaxPageSize) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "page_size: must be in [0, 1000] (0 = 50), got " + std::to_string(req->page_size()));
  }
  storage::ListFilter filter;
  filter.tenant = tenant.name;
  filter.page_size = req->page_size() == 0 ? kDefaultPageSize : req->page_size();
  if (Status s = DecodePageToken(req->page_token(), &filter.after_seq); !s.ok()) return ToGrpcStatus(s);
  JobFilter parsed;
  if (Status s = ParseJobFilter(req->filter(), &parsed); !s.ok()) return ToGrpcStatus(s);
  filter.state = parsed.state;
  filter.kind = parsed.kind;
  if (!req->parent().empty()) {
    filter.parent_id = JobIdFromName(req->parent());
    storage::JobRecord parent;
    if (Status s = store_->Get(filter.tenant, filter.parent_id, &parent); !s.ok()) {
      if (s.code() == Status::Code::kNotFound) {
        return grpc::Status(grpc::StatusCode::NOT_FOUND, "parent: no job " + filter.parent_id);
      }
      return ToGrpcStatus(s);
    }
  }

  storage::ListPage page;
  if (Status s = store_->List(filter, &page); !s.ok()) return ToGrpcStatus(s);
  for (const storage::JobRecord& record : page.jobs) {
    if (Status s = ApiJob(record, resp->add_jobs()); !s.ok()) return ToGrpcStatus(s);
  }
  resp->set_next_page_token(EncodePageToken(page.next_after_seq));
  return grpc::Status::OK;
}

grpc::Status SorterServiceImpl::CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::Job* resp) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  storage::JobRecord record;
  Tenant caller;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &caller); !s.ok()) return s;
  const std::string& tenant = caller.name;
  storage::JobRecord before;
  if (Status s = store_->Get(tenant, id, &before); !s.ok()) return ToGrpcStatus(s);
  if (Status s = store_->RequestCancel(tenant, id, NowMicros(), &record); !s.ok()) return ToGrpcStatus(s);
  events_->Notify(id);
  if (!storage::IsTerminal(before.state)) {
    rpc::Log(rpc::LogLevel::kInfo, "job_cancel_requested", {{"job", id}, {"tenant", tenant}});
    // A queued retry that ran before ends here; a running job ends when its worker stops.
    if (record.child_count == 0 && storage::IsTerminal(record.state)) ObserveJobEnd(record);
  }
  if (options_.sweeps != nullptr && (record.child_count > 0 || !record.parent_id.empty())) {
    // A sweep may have ended now (no child was running), or this was its last live point.
    if (record.child_count > 0) {
      options_.sweeps->OnCancelRequested(id);
    } else {
      options_.sweeps->OnJobFinished(id);
    }
    if (Status s = store_->Get(tenant, id, &record); !s.ok()) return ToGrpcStatus(s);
  }
  return ToGrpcStatus(ApiJob(record, resp));
}

grpc::Status SorterServiceImpl::RetryJob(grpc::ServerContext* ctx, const v1::RetryJobRequest* req, v1::Job* resp) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  Tenant caller;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &caller); !s.ok()) return s;
  storage::JobRecord record;
  if (Status s = store_->Retry(caller.name, id, NowMicros(), &record); !s.ok()) return ToGrpcStatus(s);
  events_->Notify(id);
  rpc::Log(rpc::LogLevel::kInfo, "job_retry", {{"job", id}, {"tenant", caller.name}, {"reason", "RetryJob"}});
  if (options_.sweeps != nullptr && (record.child_count > 0 || !record.parent_id.empty())) {
    // The points of a sweep run again; a sweep with nothing to re-run is aggregated again.
    options_.sweeps->OnRetried(record);
    if (Status s = store_->Get(caller.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  }
  return ToGrpcStatus(ApiJob(record, resp));
}

grpc::Status SorterServiceImpl::WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                                         grpc::ServerWriter<v1::Job>* writer) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  Tenant caller;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &caller); !s.ok()) return s;
  const std::string& tenant = caller.name;

  // See job_events.h for why the version is taken before each read.
  uint64_t seen = events_->Version(id);
  storage::JobRecord record;
  if (Status s = store_->Get(tenant, id, &record); !s.ok()) return ToGrpcStatus(s);
  v1::Job last;
  if (Status s = ApiJob(record, &last); !s.ok()) return ToGrpcStatus(s);
  if (!writer->Write(last)) return grpc::Status(grpc::StatusCode::CANCELLED, "watcher went away");

  auto last_read = std::chrono::steady_clock::now();
  while (!storage::IsTerminal(record.state)) {
    // The sync API has no callback for a cancelled call, so waits are sliced to notice a
    // departed client (or server shutdown) quickly; the store is read only on a change or
    // when the fallback poll interval has passed.
    const bool changed = events_->WaitForChange(id, seen, std::min(kCancelCheck, options_.watch_poll));
    if (ctx->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "watch cancelled");
    if (!changed && std::chrono::steady_clock::now() - last_read < options_.watch_poll) continue;
    last_read = std::chrono::steady_clock::now();
    seen = events_->Version(id);
    if (Status s = store_->Get(tenant, id, &record); !s.ok()) return ToGrpcStatus(s);
    v1::Job job;
    if (Status s = ApiJob(record, &job); !s.ok()) return ToGrpcStatus(s);
    if (!WatchedFieldsDiffer(job, last)) continue;
    if (!writer->Write(job)) return grpc::Status(grpc::StatusCode::CANCELLED, "watcher went away");
    last = std::move(job);
  }
  return grpc::Status::OK;
}

grpc::Status SorterServiceImpl::GetResults(grpc::ServerContext* ctx, const v1::GetResultsRequest* req,
                                           v1::Results* resp) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  storage::JobRecord record;
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  if (grpc::Status s = CheckResultsReadable(id, record); !s.ok()) return s;
  const std::string path = options_.results_dir + "/" + record.result_file;
  try {
    if (Status s = storage::ReadResultFile(path, resp); !s.ok()) {
      // The file of a SUCCEEDED job must exist and read: anything else is the server's fault.
      const bool corrupt = s.code() == Status::Code::kCorruption;
      return grpc::Status(corrupt ? grpc::StatusCode::DATA_LOSS : grpc::StatusCode::INTERNAL,
                          "result file of job " + id + ": " + s.message());
    }
  } catch (const std::exception& e) {
    return grpc::Status(grpc::StatusCode::DATA_LOSS, "result file of job " + id + ": " + e.what());
  }
  resp->set_result_path(results_dir_abs_ + "/" + record.result_file);
  return grpc::Status::OK;
}

grpc::Status SorterServiceImpl::GetCapabilities(grpc::ServerContext* ctx, const v1::GetCapabilitiesRequest* /*req*/,
                                                v1::Capabilities* resp) {
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  resp->set_engine_version(options_.engine_version);
  for (const scenario::RunKind& kind : scenario::kRunKinds) resp->add_run_kinds(kind.name);
  const google::protobuf::EnumDescriptor* integrators = v1::Integrator_descriptor();
  for (int i = 0; i < integrators->value_count(); ++i) {
    if (integrators->value(i)->number() != 0) resp->add_integrators(integrators->value(i)->name());
  }
  resp->set_max_belt_velocities(kMaxBeltVelocities);
  resp->set_max_population(kMaxPopulation);
  return grpc::Status::OK;
}

grpc::Status SorterServiceImpl::ListActivations(grpc::ServerContext* ctx, const v1::ListActivationsRequest* req,
                                                v1::ListActivationsResponse* resp) {
  const std::string id = JobIdFromName(req->job());
  if (id.empty()) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "job: required");
  if (Status s = CheckListActivationsRequest(*req, id); !s.ok()) return ToGrpcStatus(s);
  storage::JobRecord record;
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  if (record.state != storage::JobState::kSucceeded) {
    const auto state = static_cast<v1::JobState>(static_cast<int>(record.state));
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "job " + id + " is " + v1::JobState_Name(state) + "; its nozzle log exists once it SUCCEEDED");
  }
  if (record.kind != "sorting") {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "job " + id + " is a " + record.kind + " job; only sorting jobs have a nozzle log");
  }
  if (record.results_removed_us != 0) return ResultsRemoved(id, record.results_removed_us);
  if (!IsPlainFileName(record.result_file)) {
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        "job " + id + " records an unusable result file name; refusing to read it");
  }
  const Status s = ListActivationsPage(options_.results_dir + "/" + record.result_file, id, *req, resp);
  switch (s.code()) {
    case Status::Code::kOk: return grpc::Status::OK;
    case Status::Code::kInvalidArgument:
    case Status::Code::kFailedPrecondition: return ToGrpcStatus(s);
    // The file of a SUCCEEDED job must exist and read: anything else is the server's fault.
    case Status::Code::kCorruption:
      return grpc::Status(grpc::StatusCode::DATA_LOSS, "result file of job " + id + ": " + s.message());
    default: return grpc::Status(grpc::StatusCode::INTERNAL, "result file of job " + id + ": " + s.message());
  }
}

grpc::Status SorterServiceImpl::UploadAsset(grpc::ServerContext* ctx, grpc::ServerReader<v1::AssetChunk>* reader,
                                            v1::Asset* resp) {
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (options_.asset_store == nullptr) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "this server stores no assets");
  }
  v1::AssetChunk chunk;
  if (!reader->Read(&chunk) || !chunk.has_header()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "header: the first message of UploadAsset must be the header");
  }
  const v1::AssetHeader header = chunk.header();
  const auto max = static_cast<uint64_t>(options_.asset_store->max_bytes());
  if (header.size() == 0) return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "header.size: must be >= 1 byte");
  if (header.size() > max) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "header.size: at most " + std::to_string(max) +
                                                                  " bytes (--max-asset-mib), got " +
                                                                  std::to_string(header.size()));
  }
  // Before reading the bytes: the declared size is what the upload would add.
  if (grpc::Status quota = CheckStorageQuota(tenant, StoredUseOf(tenant), static_cast<int64_t>(header.size()),
                                             "this upload adds");
      !quota.ok()) {
    return quota;
  }
  if (!header.digest().empty() && !IsAssetDigest(header.digest())) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "header.digest: must be \"sha256:\" and 64 lowercase hex digits");
  }
  std::string bytes;
  bytes.reserve(header.size());
  while (reader->Read(&chunk)) {
    if (chunk.has_header()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "only the first message of UploadAsset may be a header");
    }
    if (chunk.data().size() > header.size() - bytes.size()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "the upload exceeds header.size of " + std::to_string(header.size()) + " bytes");
    }
    bytes += chunk.data();
  }
  if (bytes.size() != header.size()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the upload ended after " + std::to_string(bytes.size()) +
                                                                " of header.size " + std::to_string(header.size()) +
                                                                " bytes");
  }
  if (const std::string actual = scenario::AssetDigestOf(bytes); !header.digest().empty() && header.digest() != actual) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "header.digest: the bytes have digest " + actual + ", not " + header.digest());
  }
  std::string digest;
  if (Status s = options_.asset_store->Put(tenant.name, bytes, &digest); !s.ok()) return ToGrpcStatus(s);
  resp->set_digest(digest);
  resp->set_size(bytes.size());
  rpc::Log(rpc::LogLevel::kInfo, "asset_stored",
           {{"tenant", tenant.name}, {"digest", digest}, {"bytes", std::to_string(bytes.size())}});
  return grpc::Status::OK;
}

StoredUse SorterServiceImpl::StoredUseOf(const Tenant& tenant) const {
  StoredUse use;
  // Only a tenant with the quota pays for the count: the asset sum walks a folder, and
  // CreateJob is the service's hottest call.
  if (options_.stored != nullptr && tenant.quotas.max_stored_bytes() > 0) {
    use.result_bytes = options_.stored->ResultBytes(tenant.name);
    use.asset_bytes = options_.stored->AssetBytes(tenant.name);
  }
  return use;
}

grpc::Status SorterServiceImpl::DeleteResults(grpc::ServerContext* ctx, const v1::DeleteResultsRequest* req,
                                              v1::Job* resp) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  if (options_.retention == nullptr) {
    return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "this server does not delete results");
  }
  storage::JobRecord record;
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  if (!storage::IsTerminal(record.state)) {
    const auto state = static_cast<v1::JobState>(static_cast<int>(record.state));
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "job " + id + " is " + v1::JobState_Name(state) + "; its results can be deleted once it ended");
  }
  // A sweep's points first, then its table: a crash in between leaves a table whose
  // points are gone, never points without the record of their removal.
  std::vector<std::string> files;
  if (record.child_count > 0) {
    std::vector<storage::JobRecord> children;
    if (Status s = store_->ListChildren(id, &children); !s.ok()) return ToGrpcStatus(s);
    for (const storage::JobRecord& c : children) {
      if (!c.result_file.empty() && c.results_removed_us == 0) files.push_back(c.result_file);
    }
  }
  if (!record.result_file.empty() && record.results_removed_us == 0) files.push_back(record.result_file);
  const int64_t now = NowMicros();
  for (const std::string& file : files) {
    if (!IsPlainFileName(file)) continue;
    if (Status s = options_.retention->RemoveFile(file, now, nullptr); !s.ok()) return ToGrpcStatus(s);
  }
  rpc::Log(rpc::LogLevel::kInfo, "results_deleted",
           {{"job", id}, {"tenant", tenant.name}, {"files", std::to_string(files.size())}});
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  return ToGrpcStatus(ApiJob(record, resp));
}

grpc::Status SorterServiceImpl::GetResultFile(grpc::ServerContext* ctx, const v1::GetResultFileRequest* req,
                                              grpc::ServerWriter<v1::ResultFileChunk>* writer) {
  const std::string id = JobIdFromName(req->id());
  if (id.empty()) return InvalidId();
  Tenant tenant;
  if (grpc::Status s = TenantOf(options_.auth, *ctx, &tenant); !s.ok()) return s;
  storage::JobRecord record;
  if (Status s = store_->Get(tenant.name, id, &record); !s.ok()) return ToGrpcStatus(s);
  if (grpc::Status s = CheckResultsReadable(id, record); !s.ok()) return s;
  const std::string name = req->name().empty() ? record.result_file : req->name();
  if (!IsPlainFileName(name)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "name: must be a plain file name of the job");
  }
  const std::string path = options_.results_dir + "/" + name;
  std::error_code ec;
  if (!IsFileOfJob(record.result_file, name) || !std::filesystem::is_regular_file(path, ec)) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "job " + id + " has no file " + name);
  }
  v1::ResultFileChunk first;
  v1::ResultFileHeader* header = first.mutable_header();
  header->set_name(name);
  std::string sha;
  int64_t size = 0;
  if (Status s = rpc::FileSha256Hex(path, &sha, &size); !s.ok()) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "result file of job " + id + ": " + s.message());
  }
  header->set_size(size);
  header->set_sha256(sha);
  if (req->offset() < 0 || req->offset() > size) {
    return grpc::Status(grpc::StatusCode::OUT_OF_RANGE, "offset: must be in [0, " + std::to_string(size) +
                                                            "] (the file's size), got " + std::to_string(req->offset()));
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(req->offset());
  constexpr size_t kChunkBytes = size_t{1} << 20;
  std::string block(kChunkBytes, '\0');
  int64_t offset = req->offset();
  first.set_offset(offset);
  v1::ResultFileChunk chunk = std::move(first);  // the header rides on the first chunk
  do {
    in.read(block.data(), static_cast<std::streamsize>(std::min<int64_t>(kChunkBytes, size - offset)));
    const std::streamsize n = in.gcount();
    chunk.set_offset(offset);
    chunk.set_data(block.data(), static_cast<size_t>(std::max<std::streamsize>(n, 0)));
    if (!writer->Write(chunk)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    offset += std::max<std::streamsize>(n, 0);
    chunk.Clear();
    if (n <= 0) break;
  } while (offset < size);
  if (offset != size) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "result file of job " + id + ": short read at byte " +
                                                        std::to_string(offset) + " of " + std::to_string(size));
  }
  return grpc::Status::OK;
}

}  // namespace sorter::server
