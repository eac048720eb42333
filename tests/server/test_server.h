// A real sorter server for tests: a SQLite job store in a fresh temp directory, the real
// service classes, and a gRPC server on 127.0.0.1:0 configured as sorterd configures its
// own (server_setup.h), with client stubs connected to it.
#pragma once

#include "tests/common/temp_dir.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "server/job_events.h"
#include "server/lease_reaper.h"
#include "server/result_retention.h"
#include "server/server_setup.h"
#include "server/sorter_service.h"
#include "server/stored_bytes.h"
#include "server/sweep_jobs.h"
#include "server/worker_service.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "sorter/v1/worker_service.grpc.pb.h"
#include "storage/job_store.h"

namespace sorter::server::test {

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

#define ASSERT_GRPC_OK(expr)                                                        \
  do {                                                                              \
    const ::grpc::Status _s = (expr);                                               \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.error_code() << " " << _s.error_message(); \
  } while (0)

// A fresh directory per test, removed afterwards, so tests can run in parallel.
class TempDir : public sorter::test_util::TempDir {
 public:
  TempDir() : sorter::test_util::TempDir("sorter_server_") {}
};

// The smallest valid adjustment job: one material, every optional field absent.
inline v1::JobSpec MinimalSpec() {
  v1::JobSpec spec;
  v1::Scenario* sc = spec.mutable_scenario();
  sc->set_name("minimal");
  v1::Material* m = sc->add_materials();
  m->set_name("brick");
  m->set_particle_class(v1::PARTICLE_CLASS_REJECT);
  m->set_mass_min(0.001);
  m->set_mass_max(0.002);
  m->set_projection_area_min(1e-4);
  m->set_projection_area_max(2e-4);
  sc->mutable_adjustment();
  return spec;
}

// A retry policy without backoff, so that tests that are not about backoff can lease a
// re-queued job at once.
inline storage::RetryPolicy NoBackoff() {
  storage::RetryPolicy p;
  p.backoff_base_us = 0;
  p.max_backoff_us = 0;
  return p;
}

struct TestServerOptions {
  std::chrono::milliseconds lease = std::chrono::seconds(10);
  bool run_reaper = false;
  std::chrono::milliseconds reaper_period = std::chrono::milliseconds(100);
  std::chrono::milliseconds watch_poll = std::chrono::seconds(1);
  int max_sweep_points = scenario::kDefaultMaxSweepPoints;
  storage::RetryPolicy retry = NoBackoff();   // sorterd: --max-*-attempts, --retry-backoff-seconds
  int64_t default_max_wall_us = 0;            // sorterd --max-job-wall-seconds
  const AuthConfig* auth = nullptr;           // tenants; null = auth off (tenant "local")
  storage::LeaseLimits lease_limits;          // tenants' max_running_jobs
  int64_t result_ttl_us = 0;                  // sorterd --result-retention-days (passes: retention().RunOnce)
};

class TestServer {
 public:
  explicit TestServer(TestServerOptions options = {}) {
    results_dir_ = dir_.File("results");
    std::filesystem::create_directories(results_dir_);
    const Status s = storage::OpenSqliteJobStore(dir_.File("jobs.db"), &store_);
    if (!s.ok()) ADD_FAILURE() << s.ToString();

    // Wired as sorterd wires it (server/main.cc).
    SweepJobsOptions sweep_options;
    sweep_options.results_dir = results_dir_;
    sweep_options.max_points = options.max_sweep_points;
    sweeps_ = std::make_unique<SweepJobs>(store_.get(), &events_, sweep_options);
    stored_ = std::make_unique<StoredBytes>(results_dir_, nullptr);
    ResultRetentionOptions retention_options;
    retention_options.results_dir = results_dir_;
    retention_options.result_ttl_us = options.result_ttl_us;
    retention_ = std::make_unique<ResultRetention>(store_.get(), stored_.get(), &events_, nullptr, retention_options);
    auto on_job_finished = [this](const std::string& job_id) {
      sweeps_->OnJobFinished(job_id);
      storage::JobRecord record;
      if (store_->GetById(job_id, &record).ok() && storage::IsTerminal(record.state)) stored_->AddJob(record);
    };

    SorterServiceOptions sorter_options;
    sorter_options.results_dir = results_dir_;
    sorter_options.engine_version = "0.1.0";
    sorter_options.watch_poll = options.watch_poll;
    sorter_options.sweeps = sweeps_.get();
    sorter_options.auth = options.auth;
    sorter_options.stored = stored_.get();
    sorter_options.retention = retention_.get();
    sorter_service_ = std::make_unique<SorterServiceImpl>(store_.get(), &events_, sorter_options);
    WorkerServiceOptions worker_options;
    worker_options.results_dir = results_dir_;
    worker_options.lease = options.lease;
    worker_options.on_job_finished = on_job_finished;
    worker_options.auth = options.auth;
    worker_options.retry = options.retry;
    worker_options.lease_limits = options.lease_limits;
    worker_service_ = std::make_unique<WorkerServiceImpl>(store_.get(), &events_, worker_options);

    InitGrpcServerPlugins();
    grpc::ServerBuilder builder;
    ConfigureServerBuilder(&builder);
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(sorter_service_.get());
    builder.RegisterService(worker_service_.get());
    server_ = builder.BuildAndStart();
    if (server_ == nullptr || port_ == 0) {
      ADD_FAILURE() << "server did not start";
      return;
    }
    SetServing(server_.get(), true);
    LeaseReaperOptions reaper_options;
    reaper_options.period = options.reaper_period;
    reaper_options.retry = options.retry;
    reaper_options.default_max_wall_us = options.default_max_wall_us;
    reaper_options.on_job_finished = on_job_finished;
    // Built either way, so that tests can run single passes (reaper().RunOnce()).
    reaper_ = std::make_unique<LeaseReaper>(store_.get(), &events_, reaper_options);
    if (options.run_reaper) reaper_->Start();
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials());
    sorter_ = v1::SorterService::NewStub(channel_);
    worker_ = v1::WorkerService::NewStub(channel_);
  }

  ~TestServer() {
    if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    if (reaper_) reaper_->Stop();
  }

  v1::SorterService::Stub& sorter() { return *sorter_; }
  v1::WorkerService::Stub& worker() { return *worker_; }
  std::shared_ptr<grpc::Channel> channel() { return channel_; }
  storage::JobStore* store() { return store_.get(); }
  SweepJobs& sweeps() { return *sweeps_; }
  LeaseReaper& reaper() { return *reaper_; }
  ResultRetention& retention() { return *retention_; }
  StoredBytes& stored() { return *stored_; }
  const std::string& results_dir() const { return results_dir_; }
  const TempDir& dir() const { return dir_; }

  // Unary helpers that fail the test on a non-OK status.
  v1::Job Create(const v1::JobSpec& spec, const std::string& request_id = "") {
    grpc::ClientContext ctx;
    v1::CreateJobRequest req;
    *req.mutable_spec() = spec;
    req.set_request_id(request_id);
    v1::Job job;
    const grpc::Status s = sorter_->CreateJob(&ctx, req, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }
  grpc::Status Get(const std::string& id, v1::Job* job) {
    grpc::ClientContext ctx;
    v1::GetJobRequest req;
    req.set_id(id);
    return sorter_->GetJob(&ctx, req, job);
  }
  grpc::Status Cancel(const std::string& id, v1::Job* job) {
    grpc::ClientContext ctx;
    v1::CancelJobRequest req;
    req.set_id(id);
    return sorter_->CancelJob(&ctx, req, job);
  }
  grpc::Status List(int page_size, const std::string& token, const std::string& filter,
                    v1::ListJobsResponse* resp) {
    grpc::ClientContext ctx;
    v1::ListJobsRequest req;
    req.set_page_size(page_size);
    req.set_page_token(token);
    req.set_filter(filter);
    return sorter_->ListJobs(&ctx, req, resp);
  }
  grpc::Status Lease(const std::string& worker_id, v1::LeaseJobResponse* resp) {
    grpc::ClientContext ctx;
    v1::LeaseJobRequest req;
    req.set_worker_id(worker_id);
    req.add_run_kinds("adjustment");
    return worker_->LeaseJob(&ctx, req, resp);
  }

  // Names of the files in the results folder.
  std::vector<std::string> ResultFiles() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(results_dir_)) names.push_back(e.path().filename());
    return names;
  }

 private:
  TempDir dir_;
  std::string results_dir_;
  std::unique_ptr<storage::JobStore> store_;
  JobEvents events_;
  std::unique_ptr<SweepJobs> sweeps_;
  std::unique_ptr<StoredBytes> stored_;
  std::unique_ptr<ResultRetention> retention_;
  std::unique_ptr<SorterServiceImpl> sorter_service_;
  std::unique_ptr<WorkerServiceImpl> worker_service_;
  std::unique_ptr<LeaseReaper> reaper_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::SorterService::Stub> sorter_;
  std::unique_ptr<v1::WorkerService::Stub> worker_;
};

}  // namespace sorter::server::test
