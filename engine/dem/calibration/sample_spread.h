// Mean and sample standard deviation of repeated measurements (runs over seeds, samples
// over time): what a lab reports as value and spread.
#pragma once

#include <cmath>
#include <vector>

namespace sorter::engine::dem {

struct SampleSpread {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for fewer than two values
};

inline SampleSpread Spread(const std::vector<double>& values) {
  SampleSpread s;
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(values.size() - 1));
  return s;
}

}  // namespace sorter::engine::dem
