// Shared helpers of the deterministic samplers (mass_properties.cc, shape_data.cc,
// clump_generator.cc): a seeded integer generator with a fixed, documented algorithm
// (std:: distributions differ between standard libraries, so we never use them), and the
// scanline union of intervals that both the voxel and the raster samplers count on.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace sorter::engine::clump_internal {

// SplitMix64 (Steele, Lea & Flood 2014): tiny, full-period, identical everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits; exact integer-to-double conversion.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  std::uint64_t state_;
};

// Sorts and merges [a, b) intervals in place; returns the merged list.
inline void MergeIntervals(std::vector<std::pair<double, double>>* intervals) {
  auto& v = *intervals;
  std::sort(v.begin(), v.end());
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[i].first <= v[out - 1].second) {
      v[out - 1].second = std::max(v[out - 1].second, v[i].second);
    } else {
      v[out++] = v[i];
    }
  }
  v.resize(out);
}

// Lattice points x_k = x0 + k h (k integer) inside [a, b]: first and last k (empty when
// last < first).
inline void LatticeRange(double x0, double h, double a, double b, std::int64_t* first,
                         std::int64_t* last) {
  *first = static_cast<std::int64_t>(std::ceil((a - x0) / h));
  *last = static_cast<std::int64_t>(std::floor((b - x0) / h));
}

}  // namespace sorter::engine::clump_internal
