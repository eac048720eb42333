// Process-wide counters for the Prometheus text endpoint (GET /metrics on the HTTP port).
// Counters are the server process's own and start at zero when it starts, as Prometheus
// expects of counters (a restart is seen as a reset). Gauges that describe the durable
// state (queue depth by state) are read from the job store at scrape time, not counted
// here. Every function is thread-safe and cheap (one mutex, no I/O): they are called from
// RPC handlers and the lease reaper.
//
// The exposition (RenderPrometheusText) holds aggregate numbers only: no job id, tenant
// name, label or token ever becomes a metric or a label value, so /metrics can be served
// to a scraper without a token (docs/observability.md lists every series). The one
// free-form label is the worker id of sorter_worker_sphere_steps_per_second: a name the
// authenticated worker gave itself (a pod name, "local-0"), truncated to
// kMaxWorkerIdLength, and forgotten once the worker has not reported for the worker TTL,
// so workers that come and go do not grow the series without bound.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "storage/job_store.h"

namespace sorter::server {

class ServerMetrics {
 public:
  static ServerMetrics& Global();

  // CreateJob answered: created = a new job was queued; false = an idempotent repeat or a
  // result-cache hit (cache_hit).
  void CountCreate(bool created, bool cache_hit);
  // Leases that lapsed and were reclaimed by the reaper.
  void CountLeaseExpiries(int n);
  // A job sent back to the queue for another attempt; reason "lost_worker" or "failed_run".
  void CountRetry(const std::string& reason);
  // A job that used up its attempts and moved to the dead-letter state.
  void CountDeadLetter();
  // A job reached a terminal state after running; state "SUCCEEDED", "FAILED", ...
  void ObserveJobDuration(const std::string& run_kind, const std::string& state, double seconds);
  // The engine throughput a worker last reported with its heartbeat.
  void ObserveSphereStepsPerSecond(const std::string& worker_id, double sphere_steps_per_second);

  struct Snapshot {
    long long creates_new = 0;
    long long creates_repeated = 0;
    long long cache_hits = 0;
    long long lease_expiries = 0;
    std::map<std::string, long long> retries;            // by reason
    long long dead_letters = 0;
    // Histogram of job wall durations per (kind, state): bucket upper bounds in seconds,
    // cumulative counts per bound (+Inf last), sum and count.
    struct Histogram {
      std::vector<long long> cumulative;                  // size = bounds + 1
      double sum_seconds = 0.0;
      long long count = 0;
    };
    std::map<std::pair<std::string, std::string>, Histogram> durations;
    std::map<std::string, double> sphere_steps_per_second;  // by worker id
    // Of cache_hits, those also counted in creates_repeated (CountCreate(false, true));
    // the rest were counted in creates_new. Lets the exposition split CreateJob answers
    // into the disjoint results new / repeated / cache_hit.
    long long cache_hits_repeated = 0;
  };
  Snapshot Read() const;
  static const std::vector<double>& DurationBucketsSeconds();

  // A worker's throughput is dropped from Read() when its last report is older than this
  // (default 60 s; sorterd sets a few lease lengths). Heartbeats come only while a job
  // runs, so an idle or vanished worker disappears from the gauge instead of showing its
  // last job's rate forever.
  void SetWorkerTtl(std::chrono::milliseconds ttl);
  static constexpr size_t kMaxWorkerIdLength = 128;
  static constexpr size_t kMaxWorkers = 1024;  // further worker ids are not recorded

  // Tests only: back to zero.
  void ResetForTest();

 private:
  mutable std::mutex mu_;
  Snapshot s_;
  std::chrono::milliseconds worker_ttl_{std::chrono::seconds(60)};
  std::map<std::string, std::chrono::steady_clock::time_point> worker_seen_;  // guarded by mu_
};

// What the exposition needs besides the counters.
struct MetricsScrape {
  std::string version;         // of sorterd (the CMake project version)
  std::string engine_version;  // of the simulation engine (cache key of results)
  double start_time_seconds = 0.0;  // Unix time the process started
  double now_seconds = 0.0;         // Unix time of the scrape
  // Jobs by state (JobStore::CountByState); store_ok false when that failed, and then
  // the sorter_jobs gauges are left out and sorter_job_store_up is 0.
  std::map<storage::JobState, int64_t> jobs_by_state;
  bool store_ok = true;
};

// The Prometheus text exposition format 0.0.4 (# HELP and # TYPE before every family;
// every family is present even at zero, so a dashboard's query has a series from the
// first scrape). docs/observability.md describes each family.
std::string RenderPrometheusText(const ServerMetrics::Snapshot& snapshot, const MetricsScrape& scrape);

// The Content-Type of that text.
inline constexpr const char* kPrometheusContentType = "text/plain; version=0.0.4; charset=utf-8";

// Reads the counters of ServerMetrics::Global() and the store's counts now, and renders.
std::string ScrapeMetrics(storage::JobStore* store, const std::string& version, const std::string& engine_version,
                          double start_time_seconds);

}  // namespace sorter::server
