// sorterd: the sorter service in one command (DESIGN.md §2, local default). It opens the
// job store in --data, serves SorterService and WorkerService (plus health and reflection)
// over gRPC, returns lost leases to the queue, and runs N local worker processes.
//
// stdout carries exactly one line, for scripts:   LISTENING grpc=<host>:<port>
// Everything else (logs) goes to stderr. With --http-port (the JSON API and dashboard,
// server/http_server.h) a second line follows it:  LISTENING http=<host>:<port>
// and with --metrics-port a third:                 LISTENING metrics=<host>:<port>
//
// Logs are structured (rpc/structured_log.h): one event per line, `--log-format text`
// (key=value, the default) or `json` (for a log collector); the local workers get the
// same format. GET /metrics (Prometheus text, server/metrics.h) is served on the HTTP port,
// or with --metrics-port on a listener of its own; docs/observability.md.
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
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "engine/core/build_info.h"
#include "rpc/structured_log.h"
#include "engine/core/version.h"
#include "server/auth_config.h"
#include "server/checkpoint_service.h"
#include "server/http_api.h"
#include "server/http_server.h"
#include "server/job_events.h"
#include "server/job_quotas.h"
#include "server/lease_reaper.h"
#include "server/local_workers.h"
#include "server/metrics.h"
#include "server/server_setup.h"
#include "server/sorter_service.h"
#include "server/sweep_jobs.h"
#include "server/worker_service.h"
#include "storage/job_store.h"

namespace {

// The workers' engine version (they report it in every result's provenance); it is part
// of every result-cache key.
constexpr const char* kEngineVersion = sorter::engine::kEngineVersion;
#ifdef SORTER_VERSION
constexpr const char* kServerVersion = SORTER_VERSION;
#else
constexpr const char* kServerVersion = "unknown";
#endif

using sorter::rpc::Log;
using sorter::rpc::LogLevel;

// A start-up error: logged, and main() returns 1.
int Fail(const std::string& message) {
  Log(LogLevel::kError, "startup_failed", {{"error", message}});
  return 1;
}

// host:port with IPv6 literals bracketed.
std::string JoinHostPort(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos && host.front() != '[';
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// Only this host can reach a listener on one of these.
bool IsLoopbackHost(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0 ||
         host.rfind("unix:", 0) == 0;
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
      Log(LogLevel::kInfo, "stale_upload_removed", {{"path", entry.path().string()}});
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
  app.set_version_flag("--version", sorter::engine::VersionLine("sorterd"));
  std::string data_dir = "data";
  std::string host = "127.0.0.1";
  int port = 50051;
  int workers = 2;
  int worker_threads = 0;
  double lease_seconds = 10;
  int max_sweep_points = sorter::scenario::kDefaultMaxSweepPoints;
  app.add_option("--data", data_dir, "data folder: jobs.db and results/ (created if missing)")
      ->capture_default_str();
  app.add_option("--host", host, "address to listen on")->capture_default_str();
  app.add_option("--port", port, "port to listen on; 0 picks a free one")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--workers", workers, "local worker processes")->capture_default_str()->check(CLI::Range(0, 256));
  double worker_checkpoint_seconds = 60;
  app.add_option("--worker-checkpoint-seconds", worker_checkpoint_seconds,
                 "wall time between checkpoints of a local worker's long runs (sorter-worker --checkpoint-seconds; "
                 "0 = none; docs/checkpoints.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--worker-threads", worker_threads,
                 "threads per local worker (default max(1, hardware threads / workers))")
      ->check(CLI::Range(1, 1024));
  app.add_option("--lease-seconds", lease_seconds, "lease length handed to workers")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--max-sweep-points", max_sweep_points, "largest sweep grid accepted (points = child jobs)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  // The job lifecycle (docs/job-lifecycle.md): retries, dead letter, wall-time limits.
  double retry_backoff_seconds = 10;
  double max_retry_backoff_seconds = 600;
  int max_lost_worker_attempts = 5;
  int max_failed_run_attempts = 3;
  double max_job_wall_seconds = 0;
  app.add_option("--retry-backoff-seconds", retry_backoff_seconds,
                 "delay before the first retry of a job; doubles with each retry of the same kind")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--max-retry-backoff-seconds", max_retry_backoff_seconds, "upper bound of the retry delay")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 604800.0));
  app.add_option("--max-lost-worker-attempts", max_lost_worker_attempts,
                 "leases of one job that may lapse (worker lost) before it is dead-lettered")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--max-failed-run-attempts", max_failed_run_attempts,
                 "runs of one job that may fail with a transient error before it is dead-lettered")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--max-job-wall-seconds", max_job_wall_seconds,
                 "wall-time limit of an attempt for jobs that set no spec.max_wall_seconds; 0 = none")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 2592000.0));
  // Retention (docs/job-lifecycle.md "Retention", server/result_retention.h).
  double result_retention_days = 0;
  double checkpoint_retention_hours = 0;
  double retention_sweep_seconds = 600;
  app.add_option("--result-retention-days", result_retention_days,
                 "remove result files of jobs that ended this long ago (records stay); 0 = keep until DeleteResults")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 36500.0));
  app.add_option("--checkpoint-retention-hours", checkpoint_retention_hours,
                 "remove checkpoints not written for this long of jobs that are not running; 0 = keep while the job lives")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 876000.0));
  app.add_option("--retention-sweep-seconds", retention_sweep_seconds, "time between two retention passes")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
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
  int metrics_port = -1;
  std::string metrics_host;
  app.add_option("--metrics-port", metrics_port,
                 "port of a listener serving only GET /metrics (Prometheus text, no token); 0 picks a free one; "
                 "default: /metrics on --http-port")
      ->check(CLI::Range(0, 65535));
  app.add_option("--metrics-host", metrics_host, "address the --metrics-port listener binds (default: --http-host, then --host)");
  std::string log_format = "text";
  app.add_option("--log-format", log_format, "log lines on stderr: text (key=value) or json (one object a line)")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json"}));
  // Which server files scenarios may name, and the ceilings of every job's cost estimate
  // (scenario/asset_policy.h, scenario/job_cost.h, server/job_quotas.h).
  std::string asset_dir;
  int64_t max_asset_mib = 256;
  app.add_option("--asset-dir", asset_dir,
                 "folder of operator meshes and fields that scenarios may name by relative path (default: none; "
                 "every server path in a scenario is refused)");
  app.add_option("--max-asset-mib", max_asset_mib, "largest file under --asset-dir a scenario may name, MiB")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 20));
  sorter::server::JobCeilings ceilings;
  app.add_option("--max-job-sphere-steps", ceilings.sphere_steps, "ceiling of a job's DEM sphere-steps; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-job-flight-steps", ceilings.flight_steps, "ceiling of a job's 2D-model flight steps; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-job-simulated-seconds", ceilings.simulated_seconds,
                 "ceiling of a job's simulated time, summed over its runs, s; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-job-peak-particles", ceilings.peak_particles,
                 "ceiling of the particles alive at once in a job's run; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-job-output-bytes", ceilings.output_bytes, "ceiling of a job's expected result bytes; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  bool insecure_no_auth = false;
  app.add_flag("--insecure-no-auth", insecure_no_auth,
               "allow listening on a non-loopback address without --auth-config (anyone who reaches the port "
               "may submit jobs)");
  CLI11_PARSE(app, argc, argv);
  const double start_time_seconds =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  {
    sorter::rpc::LogFormat format = sorter::rpc::LogFormat::kText;
    sorter::rpc::ParseLogFormat(log_format, &format);
    sorter::rpc::SetLogFormat(format);
    sorter::rpc::SetLogComponent("sorterd");
  }
  if (!hash_token.empty()) {
    if (hash_token == "-" && !std::getline(std::cin, hash_token)) hash_token.clear();
    if (hash_token.empty()) {
      std::cerr << "error: --hash-token: the token is empty" << std::endl;
      return 1;
    }
    std::cout << sorter::server::Sha256Hex(hash_token) << std::endl;
    return 0;
  }
  // Secure default (DESIGN.md §6): no listener beyond this host without authentication,
  // unless the operator says so in as many words.
  if (auth_config_path.empty() && !insecure_no_auth) {
    for (const std::string& h : {host, http_host, metrics_host}) {
      if (!h.empty() && !IsLoopbackHost(h)) {
        return Fail("refusing to listen on " + h +
                    " without --auth-config: give an --auth-config (sorterd --hash-token makes its hashes), listen on "
                    "127.0.0.1, or pass --insecure-no-auth");
      }
    }
  }
  sorter::scenario::AssetPolicy assets;
  if (!asset_dir.empty()) {
    std::string error;
    if (!sorter::scenario::MakeAssetFolderPolicy(asset_dir, max_asset_mib << 20, &assets, &error)) return Fail(error);
  }
  std::unique_ptr<sorter::server::AuthConfig> auth;
  if (!auth_config_path.empty()) {
    if (sorter::Status s = sorter::server::AuthConfig::Load(auth_config_path, &auth); !s.ok()) {
      return Fail(s.message());
    }
    // Local workers read it from the environment (sorter-worker --token), not from argv,
    // which other users can see. setenv() now, before any thread exists.
    const std::string token = sorter::server::RandomTokenHex();
    if (token.empty()) return Fail("cannot generate the local workers' token");
    auth->AddWorkerTokenHash("local", sorter::server::Sha256Hex(token));
    ::setenv("SORTER_WORKER_TOKEN", token.c_str(), 1);
  }
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (sorter::Status s = sorter::server::MakeServerCredentials(tls, &credentials); !s.ok()) {
    return Fail(s.message());
  }
  if (worker_threads == 0) {
    const int hw = static_cast<int>(std::thread::hardware_concurrency());
    worker_threads = std::max(1, workers > 0 ? hw / workers : hw);
  }

  const std::filesystem::path data(data_dir);
  const std::filesystem::path results = data / "results";
  std::error_code ec;
  std::filesystem::create_directories(results, ec);
  if (ec) return Fail("cannot create " + results.string() + ": " + ec.message());
  RemoveStaleUploads(results);

  std::unique_ptr<sorter::storage::JobStore> store;
  if (sorter::Status s = sorter::storage::OpenSqliteJobStore((data / "jobs.db").string(), &store); !s.ok()) {
    return Fail("job store " + (data / "jobs.db").string() + ": " + s.ToString());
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
    Log(LogLevel::kInfo, "sweeps_resumed", {{"count", std::to_string(resumed)}});
  }
  // Checkpoints of running jobs (docs/checkpoints.md) in <data>/checkpoints; those of jobs
  // that ended while the server was down, and unfinished uploads, go now.
  sorter::server::CheckpointServiceOptions checkpoint_options;
  checkpoint_options.checkpoints_dir = (data / "checkpoints").string();
  checkpoint_options.auth = auth.get();
  sorter::server::CheckpointServiceImpl checkpoint_service(store.get(), checkpoint_options);
  checkpoint_service.RemoveOrphans();
  // Tenants' uploads (server/asset_store.h), in <data>/assets, each at most --max-asset-mib.
  sorter::server::AssetStore asset_store((data / "assets").string(), max_asset_mib << 20);
  // What each tenant keeps (max_stored_bytes) and the retention of result files and
  // checkpoints. Result files no stored job names (a crash between a removal's record and
  // its deletion) go before serving.
  sorter::server::StoredBytes stored(results.string(), &asset_store);
  sorter::server::ResultRetentionOptions retention_options;
  retention_options.results_dir = results.string();
  retention_options.result_ttl_us = static_cast<int64_t>(result_retention_days * 86400e6);
  retention_options.checkpoint_ttl_us = static_cast<int64_t>(checkpoint_retention_hours * 3600e6);
  retention_options.period = std::chrono::milliseconds(static_cast<int64_t>(retention_sweep_seconds * 1000));
  sorter::server::ResultRetention retention(store.get(), &stored, &events, &checkpoint_service, retention_options);
  if (const int removed = retention.RemoveUnreferenced(); removed > 0) {
    Log(LogLevel::kInfo, "unreferenced_results_removed", {{"count", std::to_string(removed)}});
  }
  if (sorter::Status s = stored.Load(store.get()); !s.ok()) return Fail("job store: " + s.ToString());
  // After every terminal transition (and after retries, which the hooks ignore): a sweep
  // may finish, a finished job's checkpoint is deleted, and its result file (and a
  // finished sweep's table) counts for its tenant.
  const auto on_job_finished = [&sweeps, &checkpoint_service, &stored, &store](const std::string& job_id) {
    sweeps.OnJobFinished(job_id);
    checkpoint_service.OnJobFinished(job_id);
    sorter::storage::JobRecord record;
    if (!store->GetById(job_id, &record).ok() || !sorter::storage::IsTerminal(record.state)) return;
    stored.AddJob(record);
    if (!record.parent_id.empty() && store->GetById(record.parent_id, &record).ok() &&
        sorter::storage::IsTerminal(record.state)) {
      stored.AddJob(record);
    }
  };
  sorter::storage::RetryPolicy retry;
  retry.max_lost_worker_attempts = max_lost_worker_attempts;
  retry.max_failed_run_attempts = max_failed_run_attempts;
  retry.backoff_base_us = static_cast<int64_t>(retry_backoff_seconds * 1e6);
  retry.max_backoff_us = static_cast<int64_t>(max_retry_backoff_seconds * 1e6);
  // Tenants' max_running_jobs hold when leasing (server/job_quotas.h).
  sorter::storage::LeaseLimits lease_limits;
  if (!auth_config_path.empty()) {
    if (sorter::Status s = sorter::server::LoadRunningJobLimits(auth_config_path, &lease_limits); !s.ok()) {
      return Fail(s.message());
    }
  }

  sorter::server::SorterServiceOptions sorter_options;
  sorter_options.results_dir = results.string();
  sorter_options.engine_version = kEngineVersion;
  sorter_options.sweeps = &sweeps;
  sorter_options.auth = auth.get();
  sorter_options.assets = assets;
  sorter_options.asset_store = &asset_store;
  sorter_options.stored = &stored;
  sorter_options.retention = &retention;
  sorter_options.ceilings = ceilings;
  sorter::server::SorterServiceImpl sorter_service(store.get(), &events, sorter_options);
  sorter::server::WorkerServiceOptions worker_options;
  worker_options.results_dir = results.string();
  worker_options.lease = std::chrono::milliseconds(static_cast<int64_t>(lease_seconds * 1000));
  worker_options.on_job_finished = on_job_finished;
  worker_options.has_checkpoint = [&checkpoint_service](const std::string& id) { return checkpoint_service.Has(id); };
  worker_options.auth = auth.get();
  worker_options.asset_store = &asset_store;
  worker_options.retry = retry;
  worker_options.lease_limits = lease_limits;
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
      return Fail("--data path too long for the local workers' Unix socket (" + socket_target +
                  "); use a shorter --data with --tls-cert");
    }
    builder.AddListeningPort(socket_target, grpc::InsecureServerCredentials());
  }
  builder.RegisterService(&sorter_service);
  builder.RegisterService(&worker_service);
  builder.RegisterService(&checkpoint_service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || selected_port == 0) {
    return Fail("cannot listen on " + JoinHostPort(host, port));
  }
  sorter::server::SetServing(server.get(), true);
  std::cout << "LISTENING grpc=" << JoinHostPort(host, selected_port) << std::endl;
  Log(LogLevel::kInfo, "grpc_listening",
      {{"address", JoinHostPort(host, selected_port)}, {"tls", tls.cert.empty() ? "off" : "on"},
       {"auth", auth == nullptr ? "off" : "on"}, {"version", kServerVersion}});

  // GET /metrics: counters of this process and the store's counts at scrape time.
  sorter::server::ServerMetrics::Global().SetWorkerTtl(
      std::chrono::milliseconds(static_cast<int64_t>(std::max(60.0, 3 * lease_seconds) * 1000)));
  sorter::storage::JobStore* const metrics_store = store.get();
  const auto metrics_text = [metrics_store, start_time_seconds] {
    return sorter::server::ScrapeMetrics(metrics_store, kServerVersion, kEngineVersion, start_time_seconds);
  };
  // GET /healthz (the orchestrator's probe): the store answers a query.
  const auto health_text = [metrics_store]() -> std::string {
    std::map<sorter::storage::JobState, int64_t> counts;
    const sorter::Status s = metrics_store->CountByState(&counts);
    return s.ok() ? "" : "job store: " + s.ToString();
  };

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
    if (metrics_port < 0) http_options.metrics = metrics_text;
    http_options.health = health_text;
    http_server = std::make_unique<sorter::server::HttpServer>(http_api.get(), http_options);
    int http_selected = 0;
    if (sorter::Status s = http_server->Start(&http_selected); !s.ok()) return Fail(s.ToString());
    std::cout << "LISTENING http=" << JoinHostPort(http_options.host, http_selected) << std::endl;
  }
  std::unique_ptr<sorter::server::HttpServer> metrics_server;
  if (metrics_port >= 0) {
    sorter::server::HttpServerOptions metrics_options;
    metrics_options.host = !metrics_host.empty() ? metrics_host : !http_host.empty() ? http_host : host;
    metrics_options.port = metrics_port;
    metrics_options.metrics = metrics_text;
    metrics_options.health = health_text;
    metrics_options.serve_api = false;
    metrics_server = std::make_unique<sorter::server::HttpServer>(nullptr, metrics_options);
    int metrics_selected = 0;
    if (sorter::Status s = metrics_server->Start(&metrics_selected); !s.ok()) return Fail(s.ToString());
    std::cout << "LISTENING metrics=" << JoinHostPort(metrics_options.host, metrics_selected) << std::endl;
  }

  sorter::server::LeaseReaperOptions reaper_options;
  reaper_options.period = std::chrono::milliseconds(500);
  reaper_options.retry = retry;
  reaper_options.default_max_wall_us = static_cast<int64_t>(max_job_wall_seconds * 1e6);
  reaper_options.on_job_finished = on_job_finished;
  sorter::server::LeaseReaper reaper(store.get(), &events, reaper_options);
  reaper.Start();
  retention.Start();
  sorter::server::LocalWorkersOptions local_options;
  local_options.binary = sorter::server::WorkerBinaryNextToSelf();
  local_options.server_address = local_socket ? socket_target : WorkerTarget(host, selected_port);
  local_options.count = workers;
  local_options.threads = worker_threads;
  local_options.checkpoint_seconds = worker_checkpoint_seconds;
  local_options.log_format = log_format;
  local_options.asset_dir = assets.folder;
  local_options.max_asset_mib = max_asset_mib;
  sorter::server::LocalWorkers local_workers(local_options);
  if (workers > 0) local_workers.Start();

  int signal = 0;
  sigwait(&signals, &signal);
  Log(LogLevel::kInfo, "shutting_down", {{"signal", ::strsignal(signal)}});

  local_workers.Stop();
  if (http_server != nullptr) http_server->Stop();
  if (metrics_server != nullptr) metrics_server->Stop();
  sorter::server::SetServing(server.get(), false);
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  server->Wait();
  reaper.Stop();
  retention.Stop();
  Log(LogLevel::kInfo, "stopped");
  return 0;
}
