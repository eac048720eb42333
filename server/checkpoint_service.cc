#include "server/checkpoint_service.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "rpc/structured_log.h"
#include "server/grpc_status.h"
#include "server/tenant.h"
#include "storage/checkpoint_file.h"

namespace sorter::server {
namespace {

constexpr size_t kChunkBytes = size_t{1} << 20;  // 1 MiB, as CompleteJob

grpc::Status Invalid(const std::string& msg) { return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, msg); }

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

grpc::Status RequireFields(const std::string& worker_id, const std::string& job_id, const std::string& token) {
  if (worker_id.empty()) return Invalid("worker_id: required");
  if (job_id.empty()) return Invalid("job_id: required");
  if (token.empty()) return Invalid("lease_token: required");
  if (!IsSafeId(job_id)) return grpc::Status(grpc::StatusCode::NOT_FOUND, "no job " + job_id);
  return grpc::Status::OK;
}

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

}  // namespace

CheckpointServiceImpl::CheckpointServiceImpl(storage::JobStore* store, CheckpointServiceOptions options)
    : store_(store), options_(std::move(options)) {
  std::error_code ec;
  std::filesystem::create_directories(options_.checkpoints_dir, ec);
  if (ec) {
    rpc::Log(rpc::LogLevel::kError, "checkpoints_unavailable",
             {{"dir", options_.checkpoints_dir}, {"error", ec.message()}});
  }
}

std::string CheckpointServiceImpl::PathOf(const std::string& job_id) const {
  return options_.checkpoints_dir + "/" + job_id + ".h5";
}

bool CheckpointServiceImpl::Has(const std::string& job_id) const {
  if (!IsSafeId(job_id)) return false;
  std::error_code ec;
  return std::filesystem::exists(PathOf(job_id), ec);
}

grpc::Status CheckpointServiceImpl::CheckLease(const std::string& job_id, const std::string& token,
                                               storage::JobRecord* record) const {
  if (Status s = store_->GetById(job_id, record); !s.ok()) return ToGrpcStatus(s);
  if (record->state != storage::JobState::kRunning || record->lease_token != token) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "lease on job " + job_id + " is no longer held; the checkpoint call was refused");
  }
  return grpc::Status::OK;
}

grpc::Status CheckpointServiceImpl::UploadCheckpoint(grpc::ServerContext* ctx,
                                                     grpc::ServerReader<v1::CheckpointChunk>* reader,
                                                     v1::UploadCheckpointResponse* /*resp*/) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  v1::CheckpointChunk first;
  if (!reader->Read(&first) || !first.has_header()) return Invalid("the first message of UploadCheckpoint must be the header");
  const v1::CheckpointHeader& h = first.header();
  if (grpc::Status s = RequireFields(h.worker_id(), h.job_id(), h.lease_token()); !s.ok()) return s;
  if (h.size() == 0 || h.size() > options_.max_checkpoint_bytes) {
    return Invalid("size: must be in [1, " + std::to_string(options_.max_checkpoint_bytes) + "] bytes, got " +
                   std::to_string(h.size()));
  }
  storage::JobRecord record;
  // Fencing before any data is accepted.
  if (grpc::Status s = CheckLease(h.job_id(), h.lease_token(), &record); !s.ok()) return s;

  std::string state;
  state.reserve(static_cast<size_t>(h.size()));
  v1::CheckpointChunk chunk;
  while (reader->Read(&chunk)) {
    if (chunk.has_header()) return Invalid("only the first message of UploadCheckpoint may be a header");
    if (chunk.data().size() > kChunkBytes) return Invalid("data chunks are at most 1 MiB");
    if (chunk.data().size() > h.size() - state.size()) {
      return Invalid("upload exceeds the announced size of " + std::to_string(h.size()) + " bytes");
    }
    state += chunk.data();
  }
  if (state.size() != h.size()) {
    return Invalid("upload ended after " + std::to_string(state.size()) + " of the announced " +
                   std::to_string(h.size()) + " bytes");
  }
  // Required: a zero would have skipped the check (a state whose FNV-1a is 0 is a 2^-64 case).
  if (h.checksum() == 0) return Invalid("checksum: required (FNV-1a 64 of the state bytes)");
  if (storage::CheckpointChecksum(state) != h.checksum()) {
    return grpc::Status(grpc::StatusCode::DATA_LOSS, "the checkpoint's checksum does not match its bytes");
  }

  storage::CheckpointInfo info;
  info.job_id = h.job_id();
  info.simulated_time = h.simulated_time();
  info.engine_version = h.engine_version();
  info.state_format_version = h.state_format_version();
  {
    std::lock_guard lock(files_mu_);
    // Fenced again: the lease may have lapsed during the upload.
    if (grpc::Status s = CheckLease(h.job_id(), h.lease_token(), &record); !s.ok()) return s;
    info.attempt = record.attempts;
    if (Status s = storage::WriteCheckpointFile(PathOf(h.job_id()), info, state); !s.ok()) {
      rpc::Log(rpc::LogLevel::kError, "checkpoint_write_failed", {{"job", h.job_id()}, {"error", s.ToString()}});
      return ToGrpcStatus(s);
    }
  }
  rpc::Log(rpc::LogLevel::kInfo, "checkpoint_stored",
           {{"job", h.job_id()},
            {"worker", h.worker_id()},
            {"attempt", std::to_string(info.attempt)},
            {"simulated_time_s", Seconds(info.simulated_time)},
            {"bytes", std::to_string(state.size())}});
  return grpc::Status::OK;
}

grpc::Status CheckpointServiceImpl::DownloadCheckpoint(grpc::ServerContext* ctx,
                                                       const v1::DownloadCheckpointRequest* req,
                                                       grpc::ServerWriter<v1::CheckpointChunk>* writer) {
  if (grpc::Status s = CheckWorker(options_.auth, *ctx); !s.ok()) return s;
  if (grpc::Status s = RequireFields(req->worker_id(), req->job_id(), req->lease_token()); !s.ok()) return s;
  storage::JobRecord record;
  if (grpc::Status s = CheckLease(req->job_id(), req->lease_token(), &record); !s.ok()) return s;
  storage::CheckpointInfo info;
  std::string state;
  {
    std::lock_guard lock(files_mu_);
    const std::string path = PathOf(req->job_id());
    const Status s = storage::ReadCheckpointFile(path, &info, &state);
    if (s.code() == Status::Code::kNotFound) {
      return grpc::Status(grpc::StatusCode::NOT_FOUND, "job " + req->job_id() + " has no checkpoint");
    }
    if (s.code() == Status::Code::kCorruption) {
      // Useless to every later attempt too: removed, so that the job starts over.
      rpc::Log(rpc::LogLevel::kError, "checkpoint_damaged", {{"job", req->job_id()}, {"error", s.ToString()}});
      std::error_code ec;
      std::filesystem::remove(path, ec);
      return grpc::Status(grpc::StatusCode::DATA_LOSS, "the checkpoint of job " + req->job_id() +
                                                           " is damaged and was removed: " + s.message());
    }
    if (!s.ok()) return ToGrpcStatus(s);
  }
  v1::CheckpointChunk header;
  v1::CheckpointHeader* h = header.mutable_header();
  h->set_worker_id(req->worker_id());
  h->set_job_id(req->job_id());
  h->set_size(state.size());
  h->set_simulated_time(info.simulated_time);
  h->set_engine_version(info.engine_version);
  h->set_checksum(info.checksum);
  h->set_attempt(info.attempt);
  h->set_state_format_version(info.state_format_version);
  if (!writer->Write(header)) return grpc::Status(grpc::StatusCode::CANCELLED, "the worker went away");
  for (size_t at = 0; at < state.size(); at += kChunkBytes) {
    v1::CheckpointChunk chunk;
    chunk.set_data(state.data() + at, std::min(kChunkBytes, state.size() - at));
    if (!writer->Write(chunk)) return grpc::Status(grpc::StatusCode::CANCELLED, "the worker went away");
  }
  rpc::Log(rpc::LogLevel::kInfo, "checkpoint_sent",
           {{"job", req->job_id()},
            {"worker", req->worker_id()},
            {"attempt", std::to_string(record.attempts)},
            {"from_attempt", std::to_string(info.attempt)},
            {"simulated_time_s", Seconds(info.simulated_time)}});
  return grpc::Status::OK;
}

void CheckpointServiceImpl::OnJobFinished(const std::string& job_id) {
  if (!IsSafeId(job_id)) return;
  storage::JobRecord record;
  const Status s = store_->GetById(job_id, &record);
  if (s.ok() && !storage::IsTerminal(record.state)) return;  // retried: the checkpoint serves the next attempt
  std::lock_guard lock(files_mu_);
  std::error_code ec;
  const bool removed = std::filesystem::remove(PathOf(job_id), ec);
  std::filesystem::remove(PathOf(job_id) + ".tmp", ec);
  if (removed) rpc::Log(rpc::LogLevel::kInfo, "checkpoint_deleted", {{"job", job_id}});
}

int CheckpointServiceImpl::RemoveNotRunningOlderThan(int64_t cutoff_us) {
  int removed = 0;
  std::error_code ec;
  std::lock_guard lock(files_mu_);
  for (const auto& entry : std::filesystem::directory_iterator(options_.checkpoints_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= 3 || name.compare(name.size() - 3, 3, ".h5") != 0) continue;
    std::error_code time_ec;
    const auto written = std::filesystem::last_write_time(entry.path(), time_ec);
    if (time_ec) continue;
    const int64_t written_us = std::chrono::duration_cast<std::chrono::microseconds>(
                                   std::chrono::file_clock::to_sys(written).time_since_epoch())
                                   .count();
    if (written_us >= cutoff_us) continue;
    storage::JobRecord record;
    const Status s = store_->GetById(name.substr(0, name.size() - 3), &record);
    if (s.ok() && record.state == storage::JobState::kRunning) continue;  // in use
    std::error_code rm;
    if (std::filesystem::remove(entry.path(), rm)) {
      ++removed;
      rpc::Log(rpc::LogLevel::kInfo, "checkpoint_expired", {{"job", name.substr(0, name.size() - 3)}});
    }
  }
  return removed;
}

int CheckpointServiceImpl::RemoveOrphans() {
  int removed = 0;
  std::error_code ec;
  std::lock_guard lock(files_mu_);
  for (const auto& entry : std::filesystem::directory_iterator(options_.checkpoints_dir, ec)) {
    const std::string name = entry.path().filename().string();
    bool remove = false;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
      remove = true;  // an upload the previous run did not finish
    } else if (name.size() > 3 && name.compare(name.size() - 3, 3, ".h5") == 0) {
      storage::JobRecord record;
      const Status s = store_->GetById(name.substr(0, name.size() - 3), &record);
      remove = s.code() == Status::Code::kNotFound || (s.ok() && storage::IsTerminal(record.state));
    }
    if (!remove) continue;
    std::error_code rm;
    if (std::filesystem::remove(entry.path(), rm)) {
      ++removed;
      rpc::Log(rpc::LogLevel::kInfo, "stale_checkpoint_removed", {{"path", entry.path().string()}});
    }
  }
  return removed;
}

}  // namespace sorter::server
