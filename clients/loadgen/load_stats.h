// Latency samples and their summary (nearest-rank percentiles), shared by the create and
// watch benchmarks of sorter-loadgen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sorter::loadgen {

struct LatencySummary {
  int64_t count = 0;
  double p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
};

// Summarises samples given in microseconds (sorts a copy). Empty input gives zeros.
LatencySummary Summarize(std::vector<int64_t> samples_us);

// The nearest-rank percentile p (0 < p <= 100) of sorted samples; 0 for none.
int64_t Percentile(const std::vector<int64_t>& sorted, double p);

// "12.34" with two decimals.
std::string Ms(double ms);

}  // namespace sorter::loadgen
