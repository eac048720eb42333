// sorter-loadgen: bounded load on a running sorterd (docs/load-and-faults.md).
//
//   sorter-loadgen --server HOST:PORT --clients 16 --creates-per-client 500 --scenario FILE
//   sorter-loadgen --server HOST:PORT --watchers 200 --watch-scenario FILE
//
// The create benchmark sends durable CreateJob calls, each with a unique request_id, and
// reports throughput and p50/p90/p99/max latency. The watch benchmark creates one job (or
// takes --watch-job) and holds --watchers WatchJob streams on it to its end, reporting how
// late the updates arrive and whether every stream saw the terminal state. Both run when
// both are asked for (creates first). A table goes to stdout, or JSON with --json.
//
// Exit status: 0 ok; 1 a call failed, an id was duplicated or a watcher missed the end;
// 2 bad options or no connection; 3 a --target-* was missed.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "engine/core/build_info.h"
#include "clients/loadgen/create_bench.h"
#include "clients/loadgen/watch_bench.h"
#include "clients/sorterctl/scenario_file.h"

namespace {

using sorter::loadgen::CreateBenchResult;
using sorter::loadgen::LatencySummary;
using sorter::loadgen::Ms;
using sorter::loadgen::WatchBenchResult;

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string JsonLatency(const LatencySummary& l) {
  std::ostringstream o;
  o << "{\"count\": " << l.count << ", \"p50_ms\": " << Ms(l.p50_ms) << ", \"p90_ms\": " << Ms(l.p90_ms)
    << ", \"p99_ms\": " << Ms(l.p99_ms) << ", \"max_ms\": " << Ms(l.max_ms) << ", \"mean_ms\": " << Ms(l.mean_ms)
    << "}";
  return o.str();
}

std::string JsonCreate(const CreateBenchResult& r) {
  std::ostringstream o;
  o << "{\"clients\": " << r.clients << ", \"attempted\": " << r.attempted << ", \"acknowledged\": " << r.acknowledged
    << ", \"distinct_ids\": " << r.distinct_ids << ", \"seconds\": " << Ms(r.elapsed_seconds)
    << ", \"creates_per_second\": " << Ms(r.per_second) << ", \"latency\": " << JsonLatency(r.latency)
    << ", \"errors\": {";
  bool first = true;
  for (const auto& [code, count] : r.errors) {
    o << (first ? "" : ", ") << JsonString(code) << ": " << count;
    first = false;
  }
  o << "}, \"first_error\": " << JsonString(r.first_error) << "}";
  return o.str();
}

std::string JsonWatch(const WatchBenchResult& r) {
  std::ostringstream o;
  o << "{\"job_id\": " << JsonString(r.job_id) << ", \"watchers\": " << r.watchers << ", \"streams_ok\": " << r.streams_ok
    << ", \"saw_terminal\": " << r.saw_terminal << ", \"final_state\": " << JsonString(r.final_state)
    << ", \"updates\": " << r.updates << ", \"min_updates_per_watcher\": " << r.min_updates
    << ", \"max_updates_per_watcher\": " << r.max_updates << ", \"early\": " << r.early
    << ", \"attach_ms_max\": " << Ms(r.attach_ms_max) << ", \"seconds\": " << Ms(r.elapsed_seconds)
    << ", \"lateness\": " << JsonLatency(r.lateness) << ", \"first_error\": " << JsonString(r.first_error) << "}";
  return o.str();
}

void PrintCreateTable(const CreateBenchResult& r) {
  std::printf("CreateJob (durable, unique request_id)\n");
  std::printf("  %-8s %9s %9s %8s %10s %8s %8s %8s %8s\n", "clients", "acked", "errors", "seconds", "creates/s",
              "p50 ms", "p90 ms", "p99 ms", "max ms");
  int64_t errors = 0;
  for (const auto& [code, count] : r.errors) errors += count;
  std::printf("  %-8d %9lld %9lld %8s %10s %8s %8s %8s %8s\n", r.clients, static_cast<long long>(r.acknowledged),
              static_cast<long long>(errors), Ms(r.elapsed_seconds).c_str(), Ms(r.per_second).c_str(),
              Ms(r.latency.p50_ms).c_str(), Ms(r.latency.p90_ms).c_str(), Ms(r.latency.p99_ms).c_str(),
              Ms(r.latency.max_ms).c_str());
  std::printf("  distinct job ids: %lld of %lld acknowledged\n", static_cast<long long>(r.distinct_ids),
              static_cast<long long>(r.acknowledged));
  for (const auto& [code, count] : r.errors) std::printf("  error %s: %lld\n", code.c_str(), static_cast<long long>(count));
  if (!r.first_error.empty()) std::printf("  first error: %s\n", r.first_error.c_str());
}

void PrintWatchTable(const WatchBenchResult& r) {
  std::printf("WatchJob fan-out on job %s (lateness = receive time - update_time)\n", r.job_id.c_str());
  std::printf("  %-8s %9s %9s %9s %8s %8s %8s %8s\n", "watchers", "updates", "terminal", "final", "p50 ms", "p99 ms",
              "max ms", "attach");
  std::printf("  %-8d %9lld %9d %9s %8s %8s %8s %8s\n", r.watchers, static_cast<long long>(r.updates), r.saw_terminal,
              r.final_state.size() > 10 ? r.final_state.substr(10).c_str() : r.final_state.c_str(),
              Ms(r.lateness.p50_ms).c_str(), Ms(r.lateness.p99_ms).c_str(), Ms(r.lateness.max_ms).c_str(),
              Ms(r.attach_ms_max).c_str());
  std::printf("  updates per watcher: %lld..%lld; streams ended OK: %d of %d; every watcher saw the end: %s\n",
              static_cast<long long>(r.min_updates), static_cast<long long>(r.max_updates), r.streams_ok, r.watchers,
              r.saw_terminal == r.watchers ? "yes" : "NO");
  if (!r.first_error.empty()) std::printf("  first stream error: %s\n", r.first_error.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sorter-loadgen: bounded create and watch load on a sorterd"};
  app.set_version_flag("--version", sorter::engine::VersionLine("sorter-loadgen"));
  std::string server = "127.0.0.1:50051";
  app.add_option("--server", server, "HOST:PORT of the sorter service")->envname("SORTER_SERVER")->capture_default_str();
  sorter::rpc::ClientChannelOptions channel_options;
  app.add_option("--token", channel_options.token, "bearer token of your tenant (prefer the environment variable)")
      ->envname("SORTER_TOKEN");
  app.add_flag("--tls", channel_options.tls, "connect with TLS, checking the server against the system's CAs");
  app.add_option("--tls-ca", channel_options.tls_ca, "PEM file of the CA that signed the server certificate (implies --tls)")
      ->envname("SORTER_TLS_CA");
  app.add_option("--tls-cert", channel_options.tls_cert, "PEM client certificate, for servers that require one");
  app.add_option("--tls-key", channel_options.tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-server-name", channel_options.tls_server_name,
                 "name to check in the server certificate (default: the host of --server)");

  sorter::loadgen::CreateBenchOptions create;
  std::string scenario_file;
  app.add_option("--clients", create.clients, "concurrent create clients, each with its own connection")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--creates-per-client", create.creates_per_client, "CreateJob calls per client")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", create.seconds, "run the creates for this long instead of a fixed count")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--scenario", scenario_file, "scenario (or JobSpec) JSON file sent in every CreateJob")
      ->check(CLI::ExistingFile);
  std::string prefix = "loadgen-" + std::to_string(getpid()) + "-" +
                       std::to_string(std::chrono::system_clock::now().time_since_epoch().count() / 1000000);
  app.add_option("--request-prefix", prefix, "prefix of the request ids (unique per run by default)");

  sorter::loadgen::WatchBenchOptions watch;
  watch.watchers = 0;
  std::string watch_scenario_file;
  app.add_option("--watchers", watch.watchers, "WatchJob streams on one job")->check(CLI::Range(0, 10000));
  app.add_option("--watch-channels", watch.channels, "connections the watch streams are spread over")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--watch-scenario", watch_scenario_file, "scenario of the job created for the watchers")
      ->check(CLI::ExistingFile);
  app.add_option("--watch-job", watch.job_id, "watch this existing job instead of creating one");
  bool keep_seed = false;
  app.add_flag("--watch-keep-seed", keep_seed,
               "keep the watch scenario's seed (by default the job gets a fresh one, so no result cache answers it)");
  app.add_option("--watch-timeout", watch.timeout_seconds, "seconds each stream may last")->capture_default_str();

  bool json = false;
  app.add_flag("--json", json, "print one JSON object instead of tables");
  double target_rate = 0, target_p99 = 0, target_late = 0;
  app.add_option("--target-creates-per-second", target_rate, "exit 3 when fewer creates per second were acknowledged");
  app.add_option("--target-create-p99-ms", target_p99, "exit 3 when the create p99 latency is above this");
  app.add_option("--target-watch-late-ms", target_late, "exit 3 when the largest watch lateness is above this");
  CLI11_PARSE(app, argc, argv);

  channel_options.target = server;
  create.channel = channel_options;
  watch.channel = channel_options;
  create.request_prefix = prefix;
  watch.request_id = prefix + "-watch";
  watch.fresh_seed = !keep_seed;
  const bool run_create = create.creates_per_client > 0 || create.seconds > 0;
  const bool run_watch = watch.watchers > 0;
  if (!run_create && !run_watch) {
    std::cerr << "sorter-loadgen: nothing to do: give --creates-per-client or --seconds, and/or --watchers\n";
    return 2;
  }
  std::string error;
  if (run_create) {
    if (scenario_file.empty()) {
      std::cerr << "sorter-loadgen: --scenario: required for the create benchmark\n";
      return 2;
    }
    if (!sorter::cli::ReadJobSpecFile(scenario_file, &create.spec, &error)) {
      std::cerr << "sorter-loadgen: --scenario: " << error << "\n";
      return 2;
    }
  }
  if (run_watch && watch.job_id.empty()) {
    if (watch_scenario_file.empty()) {
      std::cerr << "sorter-loadgen: --watch-scenario or --watch-job: required for the watch benchmark\n";
      return 2;
    }
    if (!sorter::cli::ReadJobSpecFile(watch_scenario_file, &watch.spec, &error)) {
      std::cerr << "sorter-loadgen: --watch-scenario: " << error << "\n";
      return 2;
    }
  }

  int rc = 0;
  std::string json_out = "{";
  if (run_create) {
    CreateBenchResult r;
    if (!sorter::loadgen::RunCreateBench(create, &r, &error)) {
      std::cerr << "sorter-loadgen: " << error << "\n";
      return 2;
    }
    if (!r.errors.empty() || r.distinct_ids != r.acknowledged) rc = 1;
    if ((target_rate > 0 && r.per_second < target_rate) || (target_p99 > 0 && r.latency.p99_ms > target_p99)) {
      if (rc == 0) rc = 3;
    }
    if (json) {
      json_out += "\"create\": " + JsonCreate(r);
    } else {
      PrintCreateTable(r);
    }
  }
  if (run_watch) {
    WatchBenchResult r;
    if (!sorter::loadgen::RunWatchBench(watch, &r, &error)) {
      std::cerr << "sorter-loadgen: " << error << "\n";
      return 2;
    }
    if (r.saw_terminal != r.watchers || r.streams_ok != r.watchers) rc = 1;
    if (target_late > 0 && r.lateness.max_ms > target_late && rc == 0) rc = 3;
    if (json) {
      json_out += std::string(run_create ? ", " : "") + "\"watch\": " + JsonWatch(r);
    } else {
      if (run_create) std::printf("\n");
      PrintWatchTable(r);
    }
  }
  if (json) std::printf("%s}\n", json_out.c_str());
  return rc;
}
