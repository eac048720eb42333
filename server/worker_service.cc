#include "server/worker_service.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <utility>

#include "rpc/structured_log.h"
#include "scenario/asset_policy.h"
#include "server/clock.h"
#include "server/grpc_status.h"
#include "server/job_convert.h"
#include "server/metrics.h"
#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"
#include "server/tenant.h"
#include "storage/result_tables.h"
#include "storage/snapshot_file.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

constexpr size_t kMaxProgressDetailBytes = 1000;
constexpr size_t kMaxErrorMessageBytes = 4000;
// LeaseJob skips (and fails) at most this many unreadable jobs in one call.
constexpr int kMaxLeaseSkips = 8;

grpc::Status Invalid(const std::string& msg) { return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, msg); }

grpc::Status RequireLeaseFields(const std::string& worker_id, const std::string& job_id, const std::string& token) {
  if (worker_id.empty()) return Invalid("worker_id: required");
  if (job_id.empty()) return Invalid("job_id: required");
  if (token.empty()) return Invalid("lease_token: required");
  return grpc::Status::OK;
}

// Job ids become file names: only [A-Za-z0-9_-] (store ids are "j" + 16 hex digits).
bool IsSafeId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-';
    if (!ok) return false;
  }
  return true;
}

// Cuts at a UTF-8 character boundary: a cut inside a character would make the string
// invalid UTF-8, which protobuf then refuses to serialize to clients.
std::string TruncateUtf8(const std::string& s, size_t max_bytes) {
  if (s.size() <= max_bytes) return s;
  size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

Status ErrnoStatus(const std::string& what) { return Status::IoError(what + ": " + std::strerror(errno)); }

Status WriteAll(int fd, const std::string& data, const std::string& path) {
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return ErrnoStatus("write " + path);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status FsyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return ErrnoStatus("open " + dir);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  errno = err;
  return rc == 0 ? Status::Ok() : ErrnoStatus("fsync " + dir);
}

// Removes a file on destruction unless released; keeps every error path of an upload
// from leaving a partial or rejected file behind.
class RemoveOnExit {
 public:
  explicit RemoveOnExit(std::string path) : path_(std::move(path)) {}
  ~RemoveOnExit() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  RemoveOnExit(const RemoveOnExit&) = delete;
  RemoveOnExit& operator=(const RemoveOnExit&) = delete;
  void Release() { path_.clear(); }

 private:
  std::string path_;
};

std::string SecondsText(int64_t us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", static_cast<double>(us) * 1e-6);
  return buf;
}

}  // namespace

bool IsTransientJobError(int google_rpc_code) {
  switch (static_cast<grpc::StatusCode>(google_rpc_code)) {
    case grpc::StatusCode::OK:  // a failure without a code: nothing says it would recur
    case grpc::StatusCode::UNKNOWN:
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
    case grpc::StatusCode::ABORTED:
    case grpc::StatusCode::INTERNAL:
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DATA_LOSS:
      return true;
    default:
      return false;
  }
}

WorkerServiceImpl::WorkerServiceImpl(storage::JobStore* store, JobEvents* events, WorkerServiceOptions options)
    : store_(store), events_(events), options_(std::move(options)) {}

double WorkerServiceImpl::LeaseSeconds() const {
  return std::chrono::duration<double>(options_.lease).count();
}

grpc::Status WorkerServiceImpl::LeaseJob(grpc::ServerContext* ctx, const v1::LeaseJobRequest* req,
                                         v1::LeaseJobResponse* resp) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  if (req->worker_id().empty()) return Invalid("worker_id: required");
  resp->set_lease_seconds(LeaseSeconds());
  // The store leases by priority and age only, not by kind: every worker of this build
  // runs every kind (worker_loop.cc advertises them all). A worker that names none of the
  // kinds this server knows gets nothing. Leasing by kind is for mixed fleets (issue:
  // production service).
  if (req->run_kinds_size() > 0) {
    bool can_run = false;
    for (const std::string& kind : req->run_kinds()) {
      can_run = can_run || scenario::FindRunKindByName(kind) != nullptr;
    }
    if (!can_run) {
      resp->set_leased(false);
      return grpc::Status::OK;
    }
  }
  const int64_t lease_us = std::chrono::duration_cast<std::chrono::microseconds>(options_.lease).count();
  for (int skip = 0; skip <= kMaxLeaseSkips; ++skip) {
    std::optional<storage::JobRecord> record;
    if (Status s = store_->LeaseNext(req->worker_id(), lease_us, NowMicros(), &record, options_.lease_limits);
        !s.ok()) {
      return ToGrpcStatus(s);
    }
    if (!record.has_value()) {
      resp->set_leased(false);
      return grpc::Status::OK;
    }
    events_->Notify(record->id);
    Status filled = child_specs_.Fill(&*record);
    if (Status s = filled.ok() ? ToApiJob(*record, resp->mutable_job()) : filled; !s.ok()) {
      // No worker could ever run a job whose spec does not parse: fail it now rather than
      // letting it bounce between workers until its attempts run out.
      rpc::Log(rpc::LogLevel::kError, "job_unreadable", {{"job", record->id}, {"error", s.ToString()}});
      if (Status f = store_->Fail(record->id, record->lease_token, static_cast<int>(s.code()), s.message(),
                                  NowMicros());
          !f.ok()) {
        rpc::Log(rpc::LogLevel::kError, "job_fail_error", {{"job", record->id}, {"error", f.ToString()}});
      } else {
        ObserveFinished(record->id);
      }
      events_->Notify(record->id);
      if (options_.on_job_finished) options_.on_job_finished(record->id);
      resp->clear_job();
      continue;
    }
    resp->set_leased(true);
    resp->set_lease_token(record->lease_token);
    resp->set_has_checkpoint(options_.has_checkpoint && options_.has_checkpoint(record->id));
    rpc::Log(rpc::LogLevel::kInfo, "job_leased",
             {{"job", record->id}, {"worker", req->worker_id()}, {"attempt", std::to_string(record->attempts)}});
    return grpc::Status::OK;
  }
  resp->set_leased(false);
  return grpc::Status::OK;
}

grpc::Status WorkerServiceImpl::Heartbeat(grpc::ServerContext* ctx, const v1::HeartbeatRequest* req,
                                          v1::HeartbeatResponse* resp) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  if (grpc::Status s = RequireLeaseFields(req->worker_id(), req->job_id(), req->lease_token()); !s.ok()) return s;
  int stage = req->stage();
  if (stage == v1::JOB_STAGE_UNSPECIFIED) {
    // Not reported: keep the stage the job is in.
    storage::JobRecord record;
    if (Status s = store_->GetById(req->job_id(), &record); !s.ok()) return ToGrpcStatus(s);
    stage = record.stage;
  } else if (stage < v1::JOB_STAGE_PREPARING || stage > v1::JOB_STAGE_WRITING_RESULTS) {
    return Invalid("stage: a running job reports JOB_STAGE_PREPARING, JOB_STAGE_SIMULATING or "
                   "JOB_STAGE_WRITING_RESULTS, got " + std::to_string(stage));
  }
  const v1::Progress& p = req->progress();
  if (std::isnan(p.fraction())) return Invalid("progress.fraction: must be in [0, 1], got nan");
  storage::JobProgress progress;
  // Rounding in a worker's bookkeeping must not cost it its lease: clamp, do not refuse.
  progress.fraction = std::fmin(1.0, std::fmax(0.0, p.fraction()));
  progress.detail = TruncateUtf8(p.detail(), kMaxProgressDetailBytes);
  progress.eta_seconds = p.eta_seconds();
  progress.step_index = p.step_index();
  progress.step_count = p.step_count();

  bool cancel_requested = false;
  const int64_t lease_us = std::chrono::duration_cast<std::chrono::microseconds>(options_.lease).count();
  if (Status s = store_->Heartbeat(req->job_id(), req->lease_token(), stage, progress, lease_us, NowMicros(),
                                   &cancel_requested);
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  ServerMetrics::Global().ObserveSphereStepsPerSecond(req->worker_id(), req->progress().sphere_steps_per_second());
  events_->Notify(req->job_id());
  resp->set_cancel_requested(cancel_requested);
  resp->set_lease_seconds(LeaseSeconds());
  return grpc::Status::OK;
}

grpc::Status WorkerServiceImpl::CompleteJob(grpc::ServerContext* ctx,
                                            grpc::ServerReader<v1::CompleteJobChunk>* reader,
                                            v1::CompleteJobResponse* /*resp*/) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  v1::CompleteJobChunk first;
  if (!reader->Read(&first) || !first.has_header()) {
    return Invalid("the first message of CompleteJob must be the header");
  }
  const v1::CompleteJobHeader& header = first.header();
  if (grpc::Status s = RequireLeaseFields(header.worker_id(), header.job_id(), header.lease_token()); !s.ok()) {
    return s;
  }
  if (!IsSafeId(header.job_id())) return grpc::Status(grpc::StatusCode::NOT_FOUND, "no job " + header.job_id());
  if (header.file_size() == 0 || header.file_size() > options_.max_result_bytes) {
    return Invalid("file_size: must be in [1, " + std::to_string(options_.max_result_bytes) + "] bytes, got " +
                   std::to_string(header.file_size()));
  }
  // Fencing before any data is accepted; store->Complete fences again at the end.
  storage::JobRecord record;
  if (Status s = store_->GetById(header.job_id(), &record); !s.ok()) return ToGrpcStatus(s);
  if (record.state != storage::JobState::kRunning || record.lease_token != header.lease_token()) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "lease on job " + header.job_id() + " is no longer held; the result was not accepted");
  }

  {
    std::lock_guard lock(uploads_mu_);
    if (!uploads_.insert(header.job_id()).second) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                          "an upload for job " + header.job_id() + " is already in progress");
    }
  }
  grpc::Status result = ReceiveResult(reader, header, record.attempts);
  {
    std::lock_guard lock(uploads_mu_);
    uploads_.erase(header.job_id());
  }
  // The metrics first, then the watchers: a client that sees SUCCEEDED and scrapes
  // /metrics at once must find the job counted (deploy_e2e raced here under load).
  if (result.ok()) {
    ObserveFinished(header.job_id());
    rpc::Log(rpc::LogLevel::kInfo, "job_succeeded", {{"job", header.job_id()}, {"worker", header.worker_id()}});
  }
  events_->Notify(header.job_id());
  if (result.ok() && options_.on_job_finished) options_.on_job_finished(header.job_id());
  return result;
}

grpc::Status WorkerServiceImpl::ReceiveResult(grpc::ServerReader<v1::CompleteJobChunk>* reader,
                                              const v1::CompleteJobHeader& header, int attempt) {
  const std::string& id = header.job_id();
  const std::string file_name = id + "-a" + std::to_string(attempt) + ".h5";
  const std::string final_path = options_.results_dir + "/" + file_name;
  const std::string tmp_path = final_path + ".tmp";

  // The results folder itself failed (gone, not a folder, read-only): running the job
  // again cannot help, so the job fails now with an error naming the folder and the cause,
  // instead of its lease lapsing after every attempt ("worker lost"). A FULL folder (or a
  // quota) is another matter: space comes back when an operator or the retention frees it,
  // so the job is retried with backoff like any transient failure, and the worker is told
  // UNAVAILABLE (it reports nothing more). Fenced like any Fail: a lease lost meanwhile
  // leaves the job to its current holder. `errno` is read first, as the failed call left it.
  const auto folder_error = [&](const Status& cause) {
    const bool full = errno == ENOSPC || errno == EDQUOT;
    const std::string message =
        "cannot store the result in the results folder " + options_.results_dir + ": " + cause.message();
    if (full) {
      storage::JobState state = storage::JobState::kRunning;
      if (store_->FailTransient(id, header.lease_token(), static_cast<int>(Status::Code::kUnavailable),
                                message + " (the folder is full; retried with backoff)", options_.retry, NowMicros(),
                                &state)
              .ok() &&
          storage::IsTerminal(state) && options_.on_job_finished) {
        options_.on_job_finished(id);
      }
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, message);
    }
    if (store_->Fail(id, header.lease_token(), static_cast<int>(Status::Code::kIoError), message, NowMicros()).ok() &&
        options_.on_job_finished) {
      options_.on_job_finished(id);
    }
    return grpc::Status(grpc::StatusCode::INTERNAL, message);
  };

  RemoveOnExit remove_tmp(tmp_path);
  const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return folder_error(ErrnoStatus("create " + tmp_path));
  struct CloseFd {
    int fd;
    ~CloseFd() {
      if (fd >= 0) ::close(fd);
    }
  } close_fd{fd};

  uint64_t received = 0;
  v1::CompleteJobChunk chunk;
  while (reader->Read(&chunk)) {
    if (chunk.has_header()) return Invalid("only the first message of CompleteJob may be a header");
    const std::string& data = chunk.data();
    if (data.size() > header.file_size() - received) {
      return Invalid("upload exceeds the announced file_size of " + std::to_string(header.file_size()) + " bytes");
    }
    if (Status s = WriteAll(fd, data, tmp_path); !s.ok()) return folder_error(s);
    received += data.size();
  }
  if (received != header.file_size()) {
    return Invalid("upload ended after " + std::to_string(received) + " of the announced " +
                   std::to_string(header.file_size()) + " bytes");
  }
  if (::fsync(fd) != 0) return folder_error(ErrnoStatus("fsync " + tmp_path));
  close_fd.fd = -1;
  if (::close(fd) != 0) return folder_error(ErrnoStatus("close " + tmp_path));

  // A SUCCEEDED job must have a file GetResults can read: check before publishing it.
  v1::Results results;
  Status read;
  try {
    read = storage::ReadResultFile(tmp_path, &results);
  } catch (const std::exception& e) {  // the reader parses attribute text with std::stoull
    read = Status::Corruption(e.what());
  }
  if (!read.ok()) return Invalid("the uploaded file is not a readable result file: " + read.message());
  if (results.job() != "jobs/" + id) {
    return Invalid("the uploaded file is the result of " + results.job() + ", not of jobs/" + id);
  }

  if (::rename(tmp_path.c_str(), final_path.c_str()) != 0) {
    return folder_error(ErrnoStatus("rename " + tmp_path + " to " + final_path));
  }
  remove_tmp.Release();
  RemoveOnExit remove_final(final_path);
  if (Status s = FsyncDirectory(options_.results_dir); !s.ok()) return folder_error(s);
  // Fenced: if the lease lapsed during the upload, this fails and the file goes away.
  if (Status s = store_->Complete(id, header.lease_token(), file_name, NowMicros()); !s.ok()) {
    return ToGrpcStatus(s);
  }
  remove_final.Release();
  WriteSnapshotIndex(final_path, file_name);
  return grpc::Status::OK;
}

void WorkerServiceImpl::WriteSnapshotIndex(const std::string& final_path, const std::string& file_name) {
  // ParaView opens a result's particle snapshots through an XDMF index beside the file.
  // The index is derived data: failing to write it loses nothing, so it is logged, not fatal.
  std::vector<storage::SnapshotFrameInfo> frames;
  std::vector<std::string> materials;
  if (!storage::ListSnapshotFrames(final_path, &frames, &materials).ok() || frames.empty()) return;
  const std::string xdmf = final_path.substr(0, final_path.size() - 3) + ".particles.xdmf";
  if (Status s = storage::WriteXdmfIndex(final_path, xdmf, file_name); !s.ok()) {
    rpc::Log(rpc::LogLevel::kWarn, "snapshot_index_error", {{"file", xdmf}, {"error", s.message()}});
  }
}

grpc::Status WorkerServiceImpl::FailJob(grpc::ServerContext* ctx, const v1::FailJobRequest* req,
                                        v1::FailJobResponse* /*resp*/) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  if (grpc::Status s = RequireLeaseFields(req->worker_id(), req->job_id(), req->lease_token()); !s.ok()) return s;
  const std::string& id = req->job_id();
  const int64_t now = NowMicros();
  Status s;
  if (req->cancelled()) {
    // CANCELLED, or FAILED when the stop was for the wall-time limit (the store knows).
    s = store_->AcknowledgeCancel(id, req->lease_token(), now);
    if (!s.ok()) return ToGrpcStatus(s);
    rpc::Log(rpc::LogLevel::kInfo, "job_stopped", {{"job", id}, {"worker", req->worker_id()}});
  } else {
    // JobError.code is a google.rpc code; the store records Status codes. The retry class
    // is decided on the worker's own code, before that mapping merges some of them.
    const int rpc_code = req->error().code();
    const Status::Code code = FromGrpcCode(rpc_code);
    const std::string message =
        req->error().message().empty() ? "the worker reported a failure without a message"
                                       : TruncateUtf8(req->error().message(), kMaxErrorMessageBytes);
    if (IsTransientJobError(rpc_code)) {
      storage::JobState to = storage::JobState::kFailed;
      s = store_->FailTransient(id, req->lease_token(), static_cast<int>(code), message, options_.retry, now, &to);
      if (!s.ok()) return ToGrpcStatus(s);
      if (to == storage::JobState::kQueued) {
        ServerMetrics::Global().CountRetry("failed_run");
        storage::JobRecord record;
        const bool known = store_->GetById(id, &record).ok();
        rpc::Log(rpc::LogLevel::kWarn, "job_retry",
                 {{"job", id},
                  {"reason", "failed_run"},
                  {"attempt", known ? std::to_string(record.failed_run_attempts) : "?"},
                  {"backoff_s", known ? SecondsText(std::max<int64_t>(0, record.not_before_us - now)) : "?"},
                  {"code", std::to_string(rpc_code)},
                  {"error", message}});
      } else if (to == storage::JobState::kDeadLetter) {
        ServerMetrics::Global().CountDeadLetter();
        rpc::Log(rpc::LogLevel::kError, "job_dead_letter",
                 {{"job", id}, {"reason", "failed_run"}, {"code", std::to_string(rpc_code)}, {"error", message}});
      } else {
        rpc::Log(rpc::LogLevel::kWarn, "job_failed",
                 {{"job", id}, {"code", std::to_string(rpc_code)}, {"error", message}, {"retry", "no: stop requested"}});
      }
    } else {
      s = store_->Fail(id, req->lease_token(), static_cast<int>(code), message, now);
      if (!s.ok()) return ToGrpcStatus(s);
      rpc::Log(rpc::LogLevel::kWarn, "job_failed",
               {{"job", id}, {"code", std::to_string(rpc_code)}, {"error", message}, {"retry", "no: permanent"}});
    }
  }
  ObserveFinished(id);
  events_->Notify(id);
  // A retried job is not finished; the hook looks the job up and ignores it.
  if (options_.on_job_finished) options_.on_job_finished(id);
  return grpc::Status::OK;
}

void WorkerServiceImpl::ObserveFinished(const std::string& job_id) {
  storage::JobRecord record;
  if (store_->GetById(job_id, &record).ok()) ObserveJobEnd(record);
}

grpc::Status WorkerServiceImpl::FetchAsset(grpc::ServerContext* ctx, const v1::FetchAssetRequest* req,
                                           grpc::ServerWriter<v1::AssetChunk>* writer) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  storage::JobRecord record;
  if (Status s = store_->GetById(req->job_id(), &record); !s.ok()) return ToGrpcStatus(s);
  // Fenced like every call under a lease, and only what the job names, of its own tenant.
  if (record.state != storage::JobState::kRunning || req->lease_token().empty() ||
      record.lease_token != req->lease_token()) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, "lease on job " + req->job_id() + " is not held");
  }
  if (Status s = child_specs_.Fill(&record); !s.ok()) return ToGrpcStatus(s);
  v1::JobSpec spec;
  bool named = false;
  if (spec.ParseFromString(record.spec)) {
    for (const auto& [field, digest] : scenario::AssetsOf(spec.scenario())) named = named || digest == req->digest();
  }
  if (!named || options_.asset_store == nullptr || !options_.asset_store->Has(record.tenant, req->digest())) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "job " + req->job_id() + " names no asset " + req->digest().substr(0, 80));
  }
  std::ifstream in(options_.asset_store->PathOf(record.tenant, req->digest()), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  v1::AssetChunk header;
  header.mutable_header()->set_size(bytes.size());
  header.mutable_header()->set_digest(req->digest());
  if (!writer->Write(header)) return grpc::Status::CANCELLED;
  constexpr size_t kChunk = size_t{1} << 20;
  for (size_t at = 0; at < bytes.size(); at += kChunk) {
    v1::AssetChunk chunk;
    chunk.set_data(bytes.substr(at, kChunk));
    if (!writer->Write(chunk)) return grpc::Status::CANCELLED;
  }
  return grpc::Status::OK;
}

}  // namespace sorter::server
