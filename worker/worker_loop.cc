#include "worker/worker_loop.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/core/state_stream.h"
#include "engine/core/version.h"
#include "rpc/structured_log.h"
#include "worker/job_runner.h"

namespace sorter::worker {
namespace {

using Clock = std::chrono::steady_clock;
using rpc::Log;
using rpc::LogLevel;

constexpr size_t kChunkBytes = size_t{1} << 20;  // 1 MiB per streamed message

// google.rpc.Code of a Status, for JobError.code.
int RpcCode(const Status& s) {
  switch (s.code()) {
    case Status::Code::kOk: return 0;
    case Status::Code::kCancelled: return 1;
    case Status::Code::kInvalidArgument: return 3;
    case Status::Code::kNotFound: return 5;
    case Status::Code::kAlreadyExists: return 6;
    case Status::Code::kResourceExhausted: return 8;
    case Status::Code::kFailedPrecondition: return 9;
    case Status::Code::kUnavailable: return 14;
    case Status::Code::kCorruption: return 15;  // DATA_LOSS
    case Status::Code::kIoError:
    case Status::Code::kInternal: return 13;
  }
  return 2;
}

std::chrono::system_clock::time_point Deadline(double seconds) {
  return std::chrono::system_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Sends the checkpoints of one job from a thread of its own, so that the engine only
// pays for taking the state. Holds at most one state: Busy() while one waits or is sent.
class CheckpointUploader {
 public:
  CheckpointUploader(v1::CheckpointService::Stub* stub, std::string worker_id, std::string job_id, std::string token)
      : stub_(stub), worker_id_(std::move(worker_id)), job_id_(std::move(job_id)), token_(std::move(token)) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~CheckpointUploader() { Stop(); }
  CheckpointUploader(const CheckpointUploader&) = delete;
  CheckpointUploader& operator=(const CheckpointUploader&) = delete;

  bool Busy() {
    std::lock_guard lock(mu_);
    return pending_.has_value() || sending_;
  }
  void Offer(const std::string& state, double simulated_time) {
    {
      std::lock_guard lock(mu_);
      if (stop_ || pending_.has_value() || sending_) return;
      pending_ = state;
      pending_time_ = simulated_time;
    }
    cv_.notify_all();
  }
  // Drops a state not yet sent and cancels one being sent: the run is over.
  void Stop() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
      pending_.reset();
      if (context_ != nullptr) context_->TryCancel();
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  int sent() {
    std::lock_guard lock(mu_);
    return sent_;
  }

 private:
  void Loop() {
    std::unique_lock lock(mu_);
    while (true) {
      cv_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      std::string state = std::move(*pending_);
      pending_.reset();
      const double t = pending_time_;
      sending_ = true;
      grpc::ClientContext ctx;
      ctx.set_deadline(Deadline(300));
      context_ = &ctx;
      lock.unlock();
      const auto t0 = Clock::now();
      const grpc::Status s = Upload(&ctx, state, t);
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      lock.lock();
      context_ = nullptr;
      sending_ = false;
      if (s.ok()) {
        ++sent_;
        Log(LogLevel::kInfo, "checkpoint_uploaded",
            {{"job", job_id_},
             {"simulated_time_s", Number(t)},
             {"bytes", std::to_string(state.size())},
             {"seconds", Number(seconds)}});
      } else if (!stop_) {
        // Not fatal: the run goes on, and a lost lease shows in the next heartbeat.
        Log(LogLevel::kWarn, "checkpoint_upload_failed",
            {{"job", job_id_},
             {"simulated_time_s", Number(t)},
             {"code", std::to_string(static_cast<int>(s.error_code()))},
             {"error", s.error_message()}});
      }
    }
  }

  grpc::Status Upload(grpc::ClientContext* ctx, const std::string& state, double simulated_time) {
    v1::UploadCheckpointResponse reply;
    std::unique_ptr<grpc::ClientWriter<v1::CheckpointChunk>> writer(stub_->UploadCheckpoint(ctx, &reply));
    v1::CheckpointChunk header;
    v1::CheckpointHeader* h = header.mutable_header();
    h->set_worker_id(worker_id_);
    h->set_job_id(job_id_);
    h->set_lease_token(token_);
    h->set_size(state.size());
    h->set_simulated_time(simulated_time);
    h->set_engine_version(engine::kEngineVersion);
    h->set_checksum(engine::StateChecksum(state));
    h->set_state_format_version(static_cast<int>(engine::kStateFormatVersion));
    bool ok = writer->Write(header);
    for (size_t at = 0; ok && at < state.size(); at += kChunkBytes) {
      v1::CheckpointChunk chunk;
      chunk.set_data(state.data() + at, std::min(kChunkBytes, state.size() - at));
      ok = writer->Write(chunk);
    }
    writer->WritesDone();
    return writer->Finish();
  }

  v1::CheckpointService::Stub* const stub_;
  const std::string worker_id_, job_id_, token_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::optional<std::string> pending_;  // guarded by mu_
  double pending_time_ = 0.0;
  bool sending_ = false;
  bool stop_ = false;
  int sent_ = 0;
  grpc::ClientContext* context_ = nullptr;  // the upload in flight, for Stop
  std::thread thread_;
};

// Collects the engine's progress for the heartbeat thread, carries its stop request back,
// and decides when the engine hands out a checkpoint.
class JobObserver : public engine::RunObserver {
 public:
  JobObserver(const std::atomic<bool>& process_stop, double checkpoint_seconds, CheckpointUploader* uploader)
      : process_stop_(process_stop),
        uploader_(uploader),
        interval_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(checkpoint_seconds))),
        enabled_(checkpoint_seconds > 0.0 && uploader != nullptr),
        next_checkpoint_(Clock::now() + interval_) {}
  void OnProgress(const engine::RunProgress& p) override {
    std::lock_guard<std::mutex> lock(mu_);
    latest_ = p;
  }
  bool ShouldStop() override { return stop_.load() || process_stop_.load(); }
  // Polled by the engine after every step: cheap unless the interval has passed.
  bool ShouldCheckpoint() override {
    if (!enabled_ || ShouldStop()) return false;
    const Clock::time_point now = Clock::now();
    if (now < next_checkpoint_ || uploader_->Busy()) return false;
    next_checkpoint_ = now + interval_;
    return true;
  }
  void OnCheckpoint(const std::string& state, double simulated_time) override {
    uploader_->Offer(state, simulated_time);
  }
  engine::RunProgress Latest() {
    std::lock_guard<std::mutex> lock(mu_);
    return latest_;
  }
  void RequestStop() { stop_.store(true); }

 private:
  const std::atomic<bool>& process_stop_;
  CheckpointUploader* const uploader_;
  const Clock::duration interval_;
  const bool enabled_;
  Clock::time_point next_checkpoint_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  engine::RunProgress latest_;
};

void FillProgress(const engine::RunProgress& p, v1::Progress* out) {
  out->set_fraction(p.fraction);
  out->set_detail(p.detail);
  out->set_step_index(p.step_index);
  out->set_step_count(p.step_count);
  out->set_eta_seconds(p.fraction > 0.0 ? p.elapsed_seconds * (1.0 - p.fraction) / p.fraction : -1.0);
  out->set_sphere_steps_per_second(p.elapsed_seconds > 0.0 ? static_cast<double>(p.sphere_steps) / p.elapsed_seconds : 0.0);
}

}  // namespace

WorkerLoop::WorkerLoop(std::shared_ptr<grpc::Channel> channel, WorkerOptions options)
    : stub_(v1::WorkerService::NewStub(channel)),
      checkpoints_(v1::CheckpointService::NewStub(channel)),
      options_(std::move(options)) {}

int WorkerLoop::Run() {
  int done = 0;
  double idle = options_.idle_poll_seconds;
  while (!stop_.load()) {
    v1::LeaseJobRequest request;
    request.set_worker_id(options_.worker_id);
    for (const char* kind : {"adjustment", "transport", "scene", "sorting", "static_repose", "rotating_drum",
                             "plate_impact", "calibration", "convergence"}) {
      request.add_run_kinds(kind);
    }
    v1::LeaseJobResponse response;
    grpc::ClientContext ctx;
    ctx.set_deadline(Deadline(10));
    const grpc::Status status = stub_->LeaseJob(&ctx, request, &response);
    if (!status.ok() || !response.leased()) {
      if (!status.ok() && status.error_code() != grpc::StatusCode::UNAVAILABLE) {
        Log(LogLevel::kWarn, "lease_failed",
            {{"code", std::to_string(static_cast<int>(status.error_code()))}, {"error", status.error_message()}});
      }
      // Sleep in small slices so that Stop() is honoured promptly.
      const auto until = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(idle * 1000));
      while (!stop_.load() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      idle = std::min(2.0, idle * 2.0);
      continue;
    }
    idle = options_.idle_poll_seconds;
    if (ProcessJob(response)) ++done;
    if (options_.max_jobs > 0 && done >= options_.max_jobs) break;
  }
  return done;
}

bool WorkerLoop::DownloadCheckpoint(const v1::Job& job, const std::string& token, std::string* state) {
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline(300));
  v1::DownloadCheckpointRequest req;
  req.set_worker_id(options_.worker_id);
  req.set_job_id(job.id());
  req.set_lease_token(token);
  std::unique_ptr<grpc::ClientReader<v1::CheckpointChunk>> reader(checkpoints_->DownloadCheckpoint(&ctx, req));
  v1::CheckpointChunk chunk;
  v1::CheckpointHeader header;
  bool have_header = false;
  std::string problem;
  std::string bytes;
  while (reader->Read(&chunk)) {
    if (chunk.has_header()) {
      if (have_header) problem = "a second header";
      header = chunk.header();
      have_header = true;
      bytes.reserve(static_cast<size_t>(std::min<uint64_t>(header.size(), uint64_t{1} << 30)));
      continue;
    }
    if (!have_header) problem = "data before the header";
    if (problem.empty() && chunk.data().size() > header.size() - bytes.size()) problem = "more data than announced";
    if (problem.empty()) bytes += chunk.data();
  }
  const grpc::Status s = reader->Finish();
  if (!s.ok()) {
    Log(s.error_code() == grpc::StatusCode::NOT_FOUND ? LogLevel::kInfo : LogLevel::kWarn, "checkpoint_unavailable",
        {{"job", job.id()},
         {"code", std::to_string(static_cast<int>(s.error_code()))},
         {"error", s.error_message()},
         {"action", "starting from scratch"}});
    return false;
  }
  if (problem.empty() && (!have_header || bytes.size() != header.size())) problem = "incomplete";
  if (problem.empty() && engine::StateChecksum(bytes) != header.checksum()) problem = "checksum mismatch";
  if (problem.empty() && header.engine_version() != engine::kEngineVersion) {
    // A state is bit-compatible only with the engine that wrote it.
    problem = "written by engine " + header.engine_version() + ", this is " + engine::kEngineVersion;
  }
  if (!problem.empty()) {
    Log(LogLevel::kWarn, "checkpoint_unusable",
        {{"job", job.id()}, {"reason", problem}, {"action", "starting from scratch"}});
    return false;
  }
  Log(LogLevel::kInfo, "checkpoint_downloaded",
      {{"job", job.id()},
       {"from_attempt", std::to_string(header.attempt())},
       {"simulated_time_s", Number(header.simulated_time())},
       {"bytes", std::to_string(bytes.size())}});
  *state = std::move(bytes);
  return true;
}

Status WorkerLoop::FetchAssets(const v1::Job& job, const std::string& token, scenario::AssetPolicy* assets,
                               std::vector<std::string>* files) {
  for (const auto& [field, digest] : scenario::AssetsOf(job.spec().scenario())) {
    if (assets->fetched.count(digest) > 0) continue;
    v1::FetchAssetRequest req;
    req.set_worker_id(options_.worker_id);
    req.set_job_id(job.id());
    req.set_lease_token(token);
    req.set_digest(digest);
    grpc::ClientContext ctx;
    ctx.set_deadline(Deadline(600));
    auto reader = stub_->FetchAsset(&ctx, req);
    std::string bytes;
    v1::AssetChunk chunk;
    while (reader->Read(&chunk)) {
      if (!chunk.has_header()) bytes += chunk.data();
    }
    const grpc::Status s = reader->Finish();
    if (!s.ok()) return Status::InvalidArgument(field + ": cannot fetch asset " + digest + ": " + s.error_message());
    if (const std::string actual = scenario::AssetDigestOf(bytes); actual != digest) {
      return Status::Internal(field + ": asset " + digest + " arrived damaged (its bytes have " + actual + ")");
    }
    const std::string path = options_.scratch_dir + "/" + job.id() + "-" + digest.substr(7, 16) + ".asset";
    std::ofstream(path, std::ios::binary) << bytes;
    files->push_back(path);
    assets->fetched[digest] = path;
    Log(LogLevel::kInfo, "asset_fetched", {{"job", job.id()}, {"digest", digest}, {"bytes", std::to_string(bytes.size())}});
  }
  return Status::Ok();
}

bool WorkerLoop::ReportFailure(const std::string& job_id, const std::string& token, const Status& why,
                               bool cancelled) {
  v1::FailJobRequest fail;
  fail.set_worker_id(options_.worker_id);
  fail.set_job_id(job_id);
  fail.set_lease_token(token);
  fail.set_cancelled(cancelled);
  fail.mutable_error()->set_code(RpcCode(why));
  fail.mutable_error()->set_message(why.message());
  v1::FailJobResponse reply;
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline(10));
  const grpc::Status s = stub_->FailJob(&ctx, fail, &reply);
  Log(cancelled ? LogLevel::kInfo : LogLevel::kWarn, cancelled ? "job_cancelled" : "job_failed",
      {{"job", job_id}, {"error", why.ToString()}, {"reported", s.ok() ? "yes" : s.error_message()}});
  return s.ok();
}

bool WorkerLoop::ProcessJob(const v1::LeaseJobResponse& lease) {
  const v1::Job& job = lease.job();
  const std::string& token = lease.lease_token();
  Log(LogLevel::kInfo, "job_started",
      {{"job", job.id()},
       {"kind", job.run_kind()},
       {"attempt", std::to_string(job.attempts())},
       {"has_checkpoint", lease.has_checkpoint() ? "yes" : "no"}});
  std::string resume_state;
  if (lease.has_checkpoint()) DownloadCheckpoint(job, token, &resume_state);

  CheckpointUploader uploader(checkpoints_.get(), options_.worker_id, job.id(), token);
  JobObserver observer(stop_, options_.checkpoint_seconds, &uploader);
  std::atomic<bool> cancel_requested{false}, lease_lost{false}, finished{false};
  std::atomic<int> stage{v1::JOB_STAGE_SIMULATING};
  std::mutex wake_mu;
  std::condition_variable wake;

  std::thread heartbeat([&] {
    while (!finished.load()) {
      v1::HeartbeatRequest hb;
      hb.set_worker_id(options_.worker_id);
      hb.set_job_id(job.id());
      hb.set_lease_token(token);
      hb.set_stage(static_cast<v1::JobStage>(stage.load()));
      FillProgress(observer.Latest(), hb.mutable_progress());
      v1::HeartbeatResponse reply;
      grpc::ClientContext ctx;
      ctx.set_deadline(Deadline(5));
      const grpc::Status s = stub_->Heartbeat(&ctx, hb, &reply);
      if (s.ok() && reply.cancel_requested()) {
        cancel_requested.store(true);
        observer.RequestStop();
      } else if (s.error_code() == grpc::StatusCode::FAILED_PRECONDITION ||
                 s.error_code() == grpc::StatusCode::NOT_FOUND) {
        lease_lost.store(true);
        observer.RequestStop();
      }
      std::unique_lock<std::mutex> lock(wake_mu);
      wake.wait_for(lock, std::chrono::milliseconds(static_cast<int64_t>(options_.heartbeat_seconds * 1000)),
                    [&] { return finished.load(); });
    }
  });

  const std::string file = options_.scratch_dir + "/" + job.id() + "-a" + std::to_string(job.attempts()) + ".h5";
  RunRequest request{job.id(), file, options_.threads};
  request.resume_state = std::move(resume_state);
  request.assets = options_.assets;
  std::vector<std::string> fetched_files;
  const Status fetched = FetchAssets(job, token, &request.assets, &fetched_files);
  RunReport report;
  request.report = &report;
  const auto t0 = Clock::now();
  v1::Results results;
  // The exception barrier: whatever a run throws (an allocation the machine cannot give,
  // a bug) fails this job with its cause instead of ending the worker and every retry.
  Status run = fetched;
  try {
    if (run.ok()) run = RunScenario(job.spec().scenario(), request, observer, &results);
  } catch (const std::exception& e) {
    run = Status::Internal(std::string("the run ended with an exception: ") + e.what());
  } catch (...) {
    run = Status::Internal("the run ended with an exception of unknown type");
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  uploader.Stop();
  stage.store(v1::JOB_STAGE_WRITING_RESULTS);
  if (!report.resume_refused.empty()) {
    Log(LogLevel::kWarn, "resume_refused",
        {{"job", job.id()}, {"reason", report.resume_refused}, {"action", "ran from scratch"}});
  }
  Log(LogLevel::kInfo, "job_run_finished",
      {{"job", job.id()},
       {"status", run.ok() ? "ok" : run.ToString()},
       {"wall_s", Number(wall)},
       {"resumed", report.resumed ? "yes" : "no"},
       {"resumed_at_s", Number(report.resumed_at)},
       {"resumed_step", std::to_string(report.resumed_step)},
       {"step_count", std::to_string(report.step_count)},
       {"checkpoints_uploaded", std::to_string(uploader.sent())}});

  bool reported = false;
  // An upload the server refused for good (not a transport problem) is reported with its
  // cause, so the job fails or retries by the server's policy instead of being rerun until
  // its lease lapses and it dead-letters as "worker lost".
  Status upload_refused;
  if (lease_lost.load()) {
    Log(LogLevel::kWarn, "lease_lost", {{"job", job.id()}, {"action", "result dropped"}});
  } else if (run.ok()) {
    grpc::ClientContext ctx;
    ctx.set_deadline(Deadline(600));
    v1::CompleteJobResponse reply;
    std::unique_ptr<grpc::ClientWriter<v1::CompleteJobChunk>> writer(stub_->CompleteJob(&ctx, &reply));
    v1::CompleteJobChunk header;
    header.mutable_header()->set_worker_id(options_.worker_id);
    header.mutable_header()->set_job_id(job.id());
    header.mutable_header()->set_lease_token(token);
    std::error_code size_error;
    const uintmax_t size = std::filesystem::file_size(file, size_error);
    header.mutable_header()->set_file_size(size_error ? 0 : size);
    bool ok = writer->Write(header);
    std::ifstream in(file, std::ios::binary);
    std::string buffer(kChunkBytes, '\0');
    while (ok && in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      const std::streamsize n = in.gcount();
      if (n <= 0) break;
      v1::CompleteJobChunk chunk;
      chunk.set_data(buffer.data(), static_cast<size_t>(n));
      ok = writer->Write(chunk);
    }
    writer->WritesDone();
    const grpc::Status s = writer->Finish();
    if (!s.ok()) {
      Log(LogLevel::kWarn, "complete_failed",
          {{"job", job.id()}, {"code", std::to_string(static_cast<int>(s.error_code()))}, {"error", s.error_message()}});
    } else {
      Log(LogLevel::kInfo, "job_completed", {{"job", job.id()}});
    }
    reported = s.ok();
    const bool transient = s.error_code() == grpc::StatusCode::UNAVAILABLE ||
                           s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED ||
                           s.error_code() == grpc::StatusCode::FAILED_PRECONDITION ||  // lease lost: not ours
                           s.error_code() == grpc::StatusCode::NOT_FOUND || s.error_code() == grpc::StatusCode::ABORTED;
    if (!s.ok() && !transient) upload_refused = Status::Internal("the server refused the result upload: " + s.error_message());
  }
  if (!upload_refused.ok()) {
    reported = ReportFailure(job.id(), token, upload_refused, /*cancelled=*/false);
  } else if (lease_lost.load() || run.ok()) {
    // Dropped or completed above.
  } else if (run.code() == Status::Code::kCancelled && !cancel_requested.load()) {
    // Stopped by our own shutdown: say nothing; the lease lapses and the job is re-queued
    // (and resumes from its last checkpoint).
    Log(LogLevel::kInfo, "job_abandoned", {{"job", job.id()}, {"reason", "worker stopping"}});
  } else {
    reported = ReportFailure(job.id(), token, run, cancel_requested.load() && run.code() == Status::Code::kCancelled);
  }

  finished.store(true);
  wake.notify_all();
  heartbeat.join();
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  for (const std::string& f : fetched_files) std::filesystem::remove(f, ignored);
  return reported;
}

}  // namespace sorter::worker
