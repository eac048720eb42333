#include "worker/worker_loop.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "worker/job_runner.h"

namespace sorter::worker {
namespace {

using Clock = std::chrono::steady_clock;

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

// Collects the engine's progress for the heartbeat thread and carries its stop request back.
class JobObserver : public engine::RunObserver {
 public:
  explicit JobObserver(const std::atomic<bool>& process_stop) : process_stop_(process_stop) {}
  void OnProgress(const engine::RunProgress& p) override {
    std::lock_guard<std::mutex> lock(mu_);
    latest_ = p;
  }
  bool ShouldStop() override { return stop_.load() || process_stop_.load(); }
  engine::RunProgress Latest() {
    std::lock_guard<std::mutex> lock(mu_);
    return latest_;
  }
  void RequestStop() { stop_.store(true); }

 private:
  const std::atomic<bool>& process_stop_;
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
}

}  // namespace

WorkerLoop::WorkerLoop(std::shared_ptr<grpc::Channel> channel, WorkerOptions options)
    : stub_(v1::WorkerService::NewStub(channel)), options_(std::move(options)) {}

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
        std::fprintf(stderr, "sorter-worker %s: LeaseJob: %s\n", options_.worker_id.c_str(),
                     status.error_message().c_str());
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

bool WorkerLoop::ProcessJob(const v1::LeaseJobResponse& lease) {
  const v1::Job& job = lease.job();
  const std::string& token = lease.lease_token();
  JobObserver observer(stop_);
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
  v1::Results results;
  const Status run = RunScenario(job.spec().scenario(), request, observer, &results);
  stage.store(v1::JOB_STAGE_WRITING_RESULTS);

  bool reported = false;
  if (lease_lost.load()) {
    std::fprintf(stderr, "sorter-worker %s: lease of %s lost; result dropped\n", options_.worker_id.c_str(),
                 job.id().c_str());
  } else if (run.ok()) {
    grpc::ClientContext ctx;
    ctx.set_deadline(Deadline(600));
    v1::CompleteJobResponse reply;
    std::unique_ptr<grpc::ClientWriter<v1::CompleteJobChunk>> writer(stub_->CompleteJob(&ctx, &reply));
    v1::CompleteJobChunk header;
    header.mutable_header()->set_worker_id(options_.worker_id);
    header.mutable_header()->set_job_id(job.id());
    header.mutable_header()->set_lease_token(token);
    header.mutable_header()->set_file_size(std::filesystem::file_size(file));
    bool ok = writer->Write(header);
    std::ifstream in(file, std::ios::binary);
    std::string buffer(1 << 20, '\0');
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
      std::fprintf(stderr, "sorter-worker %s: CompleteJob %s: %s\n", options_.worker_id.c_str(), job.id().c_str(),
                   s.error_message().c_str());
    }
    reported = s.ok();
  } else if (run.code() == Status::Code::kCancelled && !cancel_requested.load()) {
    // Stopped by our own shutdown: say nothing; the lease lapses and the job is re-queued.
  } else {
    v1::FailJobRequest fail;
    fail.set_worker_id(options_.worker_id);
    fail.set_job_id(job.id());
    fail.set_lease_token(token);
    fail.set_cancelled(cancel_requested.load() && run.code() == Status::Code::kCancelled);
    fail.mutable_error()->set_code(RpcCode(run));
    fail.mutable_error()->set_message(run.message());
    v1::FailJobResponse reply;
    grpc::ClientContext ctx;
    ctx.set_deadline(Deadline(10));
    reported = stub_->FailJob(&ctx, fail, &reply).ok();
  }

  finished.store(true);
  wake.notify_all();
  heartbeat.join();
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  return reported;
}

}  // namespace sorter::worker
