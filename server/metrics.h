// Process-wide counters for the Prometheus text endpoint (GET /metrics on the HTTP port).
// Counters are the server process's own and start at zero when it starts, as Prometheus
// expects of counters (a restart is seen as a reset). Gauges that describe the durable
// state (queue depth by state) are read from the job store at scrape time, not counted
// here. Every function is thread-safe and cheap (one mutex, no I/O): they are called from
// RPC handlers and the lease reaper.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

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
  };
  Snapshot Read() const;
  static const std::vector<double>& DurationBucketsSeconds();

  // Tests only: back to zero.
  void ResetForTest();

 private:
  mutable std::mutex mu_;
  Snapshot s_;
};

}  // namespace sorter::server
