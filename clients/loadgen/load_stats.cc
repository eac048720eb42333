#include "clients/loadgen/load_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace sorter::loadgen {

int64_t Percentile(const std::vector<int64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted.size()));
  const size_t index = static_cast<size_t>(std::clamp(rank, 1.0, static_cast<double>(sorted.size()))) - 1;
  return sorted[index];
}

LatencySummary Summarize(std::vector<int64_t> samples_us) {
  LatencySummary s;
  if (samples_us.empty()) return s;
  std::sort(samples_us.begin(), samples_us.end());
  s.count = static_cast<int64_t>(samples_us.size());
  s.p50_ms = Percentile(samples_us, 50) / 1000.0;
  s.p90_ms = Percentile(samples_us, 90) / 1000.0;
  s.p99_ms = Percentile(samples_us, 99) / 1000.0;
  s.max_ms = samples_us.back() / 1000.0;
  const double sum = std::accumulate(samples_us.begin(), samples_us.end(), 0.0);
  s.mean_ms = sum / static_cast<double>(samples_us.size()) / 1000.0;
  return s;
}

std::string Ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", ms);
  return buf;
}

}  // namespace sorter::loadgen
