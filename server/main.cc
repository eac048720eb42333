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
//
// Auth and TLS (DESIGN.md §6, README "Authentication and tenants"): without --auth-config
// every caller is tenant "local" and nothing asks for a token, which is meant for a
// single-user local install. With it, callers need a tenant's bearer token and workers a
// worker token; the local workers get a fresh random one through their environment. With
// --tls-cert the gRPC port speaks TLS, and the local workers connect over a Unix socket in
// --data instead (a plaintext socket only this user can reach, see below), so they need no
// certificate.
#include <grpcpp/grpcpp.h>
#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstring>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "server/auth_config.h"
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
  std::string auth_config_path;
  std::string hash_token;
  sorter::server::ServerTlsFiles tls;
  int max_request_bytes = sorter::server::kMaxReceiveMessageBytes;
  app.add_option("--auth-config", auth_config_path,
                 "tenants, token hashes and quotas (JSON of sorter.v1.AuthConfig); without it every caller is "
                 "tenant \"local\" and no token is needed (single-user local install)")
      ->check(CLI::ExistingFile);
  app.add_option("--hash-token", hash_token, "print the SHA-256 hash of TOKEN for --auth-config and exit; - reads it from stdin");
  app.add_option("--tls-cert", tls.cert, "PEM certificate chain: serve gRPC over TLS")->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls.key, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--tls-client-ca", tls.client_ca, "PEM CA bundle: require client certificates signed by it (mutual TLS)")
      ->check(CLI::ExistingFile);
  app.add_option("--max-request-bytes", max_request_bytes, "largest gRPC request accepted; larger is RESOURCE_EXHAUSTED")
      ->capture_default_str()
      ->check(CLI::Range(1 << 16, 1 << 30));
  CLI11_PARSE(app, argc, argv);
  if (!hash_token.empty()) {
    if (hash_token == "-" && !std::getline(std::cin, hash_token)) hash_token.clear();
    if (hash_token.empty()) {
      std::cerr << "error: --hash-token: the token is empty" << std::endl;
      return 1;
    }
    std::cout << sorter::server::Sha256Hex(hash_token) << std::endl;
    return 0;
  }
  std::unique_ptr<sorter::server::AuthConfig> auth;
  if (!auth_config_path.empty()) {
    if (sorter::Status s = sorter::server::AuthConfig::Load(auth_config_path, &auth); !s.ok()) {
      std::cerr << "error: " << s.message() << std::endl;
      return 1;
    }
    // Local workers read it from the environment (sorter-worker --token), not from argv,
    // which other users can see. setenv() now, before any thread exists.
    const std::string token = sorter::server::RandomTokenHex();
    if (token.empty()) {
      std::cerr << "error: cannot generate the local workers' token" << std::endl;
      return 1;
    }
    auth->AddWorkerTokenHash("local", sorter::server::Sha256Hex(token));
    ::setenv("SORTER_WORKER_TOKEN", token.c_str(), 1);
  }
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (sorter::Status s = sorter::server::MakeServerCredentials(tls, &credentials); !s.ok()) {
    std::cerr << "error: " << s.message() << std::endl;
    return 1;
  }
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
  sorter_options.auth = auth.get();
  sorter::server::SorterServiceImpl sorter_service(store.get(), &events, sorter_options);
  sorter::server::WorkerServiceOptions worker_options;
  worker_options.results_dir = results.string();
  worker_options.lease = std::chrono::milliseconds(static_cast<int64_t>(lease_seconds * 1000));
  worker_options.on_job_finished = on_job_finished;
  worker_options.auth = auth.get();
  sorter::server::WorkerServiceImpl worker_service(store.get(), &events, worker_options);

  sorter::server::InitGrpcServerPlugins();
  grpc::ServerBuilder builder;
  sorter::server::ConfigureServerBuilder(&builder, max_request_bytes);
  int selected_port = 0;
  builder.AddListeningPort(JoinHostPort(host, port), credentials, &selected_port);
  // Under TLS the local workers use a Unix socket in the data folder: it is reachable only
  // through the file system (the folder's permissions), and they still need the worker
  // token when auth is on. gRPC replaces a stale socket file of a previous run.
  const bool local_socket = !tls.cert.empty() && workers > 0;
  const std::string socket_target = "unix:" + std::filesystem::absolute(data / "worker.sock").string();
  if (local_socket) {
    if (socket_target.size() > 100) {
      std::cerr << "error: --data path too long for the local workers' Unix socket (" << socket_target
                << "); use a shorter --data with --tls-cert" << std::endl;
      return 1;
    }
    builder.AddListeningPort(socket_target, grpc::InsecureServerCredentials());
  }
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
  local_options.server_address = local_socket ? socket_target : WorkerTarget(host, selected_port);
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
