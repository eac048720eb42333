// sorterd: the sorter service in one command (DESIGN.md §2, local default). It opens the
// job store in --data, serves SorterService and WorkerService (plus health and reflection)
// over gRPC, returns lost leases to the queue, and runs N local worker processes.
//
// stdout carries exactly one line, for scripts:   LISTENING grpc=<host>:<port>
// Everything else (logs) goes to stderr. With --http-port (the JSON API and dashboard,
// server/http_server.h) a second line follows it:  LISTENING http=<host>:<port>
//
// Signals: SIGINT and SIGTERM are blocked in every thread (the mask is set before the
// first thread starts and is inherited), and main() waits for them with sigwait(), so no
// handler runs at an arbitrary point. Shutdown order: workers first (they still reach the
// server to fail or cancel their jobs), then the server (in-flight calls get 2 s), then
// the reaper; the store closes last.
#include <grpcpp/grpcpp.h>
#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstring>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "server/http_api.h"
#include "server/http_server.h"
#include "server/job_events.h"
#include "server/lease_reaper.h"
#include "server/local_workers.h"
#include "server/server_setup.h"
#include "server/sorter_service.h"
#include "server/sweep_jobs.h"
#include "server/worker_service.h"
#include "storage/job_store.h"

namespace {

constexpr const char* kEngineVersion = "0.1.0";

// host:port with IPv6 literals bracketed.
std::string JoinHostPort(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos && host.front() != '[';
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// Where local workers connect: loopback when sorterd listens on a wildcard or loopback
// address, else the address it listens on.
std::string WorkerTarget(const std::string& host, int port) {
  if (host == "0.0.0.0" || host == "::" || host == "[::]" || host == "localhost" || host == "127.0.0.1") {
    return JoinHostPort("127.0.0.1", port);
  }
  return JoinHostPort(host, port);
}

// Removes upload leftovers of a previous run (<job_id>-a<N>.h5.tmp). Only this server
// writes them, and no upload is in progress before it starts.
void RemoveStaleUploads(const std::filesystem::path& results_dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(results_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 7 && name.compare(name.size() - 7, 7, ".h5.tmp") == 0 && name.find("-a") != std::string::npos) {
      std::cerr << "removing stale upload " << entry.path().string() << std::endl;
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  // First of all, before any thread exists, so that every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  CLI::App app{"sorterd: simulation service for optical belt sorters"};
  std::string data_dir = "data";
  std::string host = "127.0.0.1";
  int port = 50051;
  int workers = 2;
  int worker_threads = 0;
  double lease_seconds = 10;
  int max_sweep_points = sorter::server::kDefaultMaxSweepPoints;
  app.add_option("--data", data_dir, "data folder: jobs.db and results/ (created if missing)")
      ->capture_default_str();
  app.add_option("--host", host, "address to listen on")->capture_default_str();
  app.add_option("--port", port, "port to listen on; 0 picks a free one")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--workers", workers, "local worker processes")->capture_default_str()->check(CLI::Range(0, 256));
  app.add_option("--worker-threads", worker_threads,
                 "threads per local worker (default max(1, hardware threads / workers))")
      ->check(CLI::Range(1, 1024));
  app.add_option("--lease-seconds", lease_seconds, "lease length handed to workers")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--max-sweep-points", max_sweep_points, "largest sweep grid accepted (points = child jobs)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  int http_port = -1;
  std::string http_host;
  std::string http_cors_origin;
  app.add_option("--http-port", http_port, "port of the HTTP/JSON API and dashboard; 0 picks a free one; off if not given")
      ->check(CLI::Range(0, 65535));
  app.add_option("--http-host", http_host, "address the HTTP server listens on (default: --host)");
  app.add_option("--http-cors-origin", http_cors_origin, "origin allowed to read the HTTP API cross-origin (default: none)");
  CLI11_PARSE(app, argc, argv);
  if (worker_threads == 0) {
    const int hw = static_cast<int>(std::thread::hardware_concurrency());
    worker_threads = std::max(1, workers > 0 ? hw / workers : hw);
  }

  const std::filesystem::path data(data_dir);
  const std::filesystem::path results = data / "results";
  std::error_code ec;
  std::filesystem::create_directories(results, ec);
  if (ec) {
    std::cerr << "error: cannot create " << results.string() << ": " << ec.message() << std::endl;
    return 1;
  }
  RemoveStaleUploads(results);

  std::unique_ptr<sorter::storage::JobStore> store;
  if (sorter::Status s = sorter::storage::OpenSqliteJobStore((data / "jobs.db").string(), &store); !s.ok()) {
    std::cerr << "error: job store " << (data / "jobs.db").string() << ": " << s.ToString() << std::endl;
    return 1;
  }

  sorter::server::JobEvents events;
  sorter::server::SweepJobsOptions sweep_options;
  sweep_options.results_dir = results.string();
  sweep_options.engine_version = kEngineVersion;
  sweep_options.max_points = max_sweep_points;
  sorter::server::SweepJobs sweeps(store.get(), &events, sweep_options);
  // Sweeps whose last point ended just before a crash are aggregated before serving
  // (sweep_jobs.h, recovery order).
  if (const int resumed = sweeps.ResumeAll(); resumed > 0) {
    std::cerr << "sorterd: finished " << resumed << " sweep(s) left unaggregated by the previous run" << std::endl;
  }
  const auto on_job_finished = [&sweeps](const std::string& job_id) { sweeps.OnJobFinished(job_id); };

  sorter::server::SorterServiceOptions sorter_options;
  sorter_options.results_dir = results.string();
  sorter_options.engine_version = kEngineVersion;
  sorter_options.sweeps = &sweeps;
  sorter::server::SorterServiceImpl sorter_service(store.get(), &events, sorter_options);
  sorter::server::WorkerServiceOptions worker_options;
  worker_options.results_dir = results.string();
  worker_options.lease = std::chrono::milliseconds(static_cast<int64_t>(lease_seconds * 1000));
  worker_options.on_job_finished = on_job_finished;
  sorter::server::WorkerServiceImpl worker_service(store.get(), &events, worker_options);

  sorter::server::InitGrpcServerPlugins();
  grpc::ServerBuilder builder;
  sorter::server::ConfigureServerBuilder(&builder);
  int selected_port = 0;
  builder.AddListeningPort(JoinHostPort(host, port), grpc::InsecureServerCredentials(), &selected_port);
  builder.RegisterService(&sorter_service);
  builder.RegisterService(&worker_service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || selected_port == 0) {
    std::cerr << "error: cannot listen on " << JoinHostPort(host, port) << std::endl;
    return 1;
  }
  sorter::server::SetServing(server.get(), true);
  std::cout << "LISTENING grpc=" << JoinHostPort(host, selected_port) << std::endl;

  // The HTTP API calls SorterService over the in-process channel (http_api.h).
  std::unique_ptr<sorter::v1::SorterService::Stub> http_stub;
  std::unique_ptr<sorter::server::HttpApi> http_api;
  std::unique_ptr<sorter::server::HttpServer> http_server;
  if (http_port >= 0) {
    grpc::ChannelArguments http_channel_args;
    http_channel_args.SetMaxReceiveMessageSize(-1);  // results of long runs exceed the 4 MB default
    http_stub = sorter::v1::SorterService::NewStub(server->InProcessChannel(http_channel_args));
    http_api = std::make_unique<sorter::server::HttpApi>(http_stub.get());
    sorter::server::HttpServerOptions http_options;
    http_options.host = http_host.empty() ? host : http_host;
    http_options.port = http_port;
    http_options.cors_origin = http_cors_origin;
    http_server = std::make_unique<sorter::server::HttpServer>(http_api.get(), http_options);
    int http_selected = 0;
    if (sorter::Status s = http_server->Start(&http_selected); !s.ok()) {
      std::cerr << "error: " << s.ToString() << std::endl;
      return 1;
    }
    std::cout << "LISTENING http=" << JoinHostPort(http_options.host, http_selected) << std::endl;
  }

  sorter::server::LeaseReaper reaper(store.get(), &events, std::chrono::milliseconds(500), on_job_finished);
  reaper.Start();
  sorter::server::LocalWorkersOptions local_options;
  local_options.binary = sorter::server::WorkerBinaryNextToSelf();
  local_options.server_address = WorkerTarget(host, selected_port);
  local_options.count = workers;
  local_options.threads = worker_threads;
  sorter::server::LocalWorkers local_workers(local_options);
  if (workers > 0) local_workers.Start();

  int signal = 0;
  sigwait(&signals, &signal);
  std::cerr << "sorterd: received " << ::strsignal(signal) << ", shutting down" << std::endl;

  local_workers.Stop();
  if (http_server != nullptr) http_server->Stop();
  sorter::server::SetServing(server.get(), false);
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  server->Wait();
  reaper.Stop();
  return 0;
}
