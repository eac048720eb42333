#include "server/metrics.h"

namespace sorter::server {

ServerMetrics& ServerMetrics::Global() {
  static ServerMetrics* metrics = new ServerMetrics();  // never destroyed: used until exit
  return *metrics;
}

const std::vector<double>& ServerMetrics::DurationBucketsSeconds() {
  // Jobs run from a second (adjustment tables) to hours (long sorting runs).
  static const std::vector<double> bounds = {1, 5, 15, 60, 300, 900, 3600, 4 * 3600.0};
  return bounds;
}

void ServerMetrics::CountCreate(bool created, bool cache_hit) {
  std::lock_guard lock(mu_);
  if (created) {
    ++s_.creates_new;
  } else {
    ++s_.creates_repeated;
  }
  if (cache_hit) ++s_.cache_hits;
}

void ServerMetrics::CountLeaseExpiries(int n) {
  std::lock_guard lock(mu_);
  s_.lease_expiries += n;
}

void ServerMetrics::CountRetry(const std::string& reason) {
  std::lock_guard lock(mu_);
  ++s_.retries[reason];
}

void ServerMetrics::CountDeadLetter() {
  std::lock_guard lock(mu_);
  ++s_.dead_letters;
}

void ServerMetrics::ObserveJobDuration(const std::string& run_kind, const std::string& state, double seconds) {
  const std::vector<double>& bounds = DurationBucketsSeconds();
  std::lock_guard lock(mu_);
  Snapshot::Histogram& h = s_.durations[{run_kind, state}];
  if (h.cumulative.empty()) h.cumulative.assign(bounds.size() + 1, 0);
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (seconds <= bounds[i]) ++h.cumulative[i];
  }
  ++h.cumulative.back();
  h.sum_seconds += seconds;
  ++h.count;
}

void ServerMetrics::ObserveSphereStepsPerSecond(const std::string& worker_id, double sphere_steps_per_second) {
  std::lock_guard lock(mu_);
  s_.sphere_steps_per_second[worker_id] = sphere_steps_per_second;
}

ServerMetrics::Snapshot ServerMetrics::Read() const {
  std::lock_guard lock(mu_);
  return s_;
}

void ServerMetrics::ResetForTest() {
  std::lock_guard lock(mu_);
  s_ = Snapshot{};
}

}  // namespace sorter::server
