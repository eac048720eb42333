// Spearman's rank correlation for trend tests: the GA and one seeded run per point scatter
// (the seed saw oscillations too), so trends are judged by rank, never by strict
// monotonicity (PHYSICS.md §6). Ties share their mean rank.
#pragma once

#include <cmath>
#include <numeric>
#include <vector>

namespace sorter::testing {

inline std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<double> r(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    double below = 0.0, equal = 0.0;
    for (double w : v) {
      below += w < v[i];
      equal += w == v[i];
    }
    r[i] = below + 0.5 * (equal - 1.0);
  }
  return r;
}

// The Pearson correlation of the ranks; NaN when either side is constant.
inline double Spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> a = Ranks(x), b = Ranks(y);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace sorter::testing
