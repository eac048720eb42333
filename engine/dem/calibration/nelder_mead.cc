#include "engine/dem/calibration/nelder_mead.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace sorter::engine::dem {

NelderMeadResult MinimiseNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    std::vector<double> x0, const std::vector<double>& lo,
                                    const std::vector<double>& hi, const NelderMeadOptions& o) {
  const size_t n = x0.size();
  assert(n >= 1 && lo.size() == n && hi.size() == n);
  NelderMeadResult result;
  auto clamp = [&](std::vector<double> x) {
    for (size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
    return x;
  };
  // Clamping sends a simplex that wants to leave the box to the same face point again and
  // again; each value is a DEM run, so a point seen before is answered from memory (the
  // objective is deterministic). It still counts against the budget, so the loop ends.
  std::vector<std::pair<std::vector<double>, double>> seen;
  auto eval = [&](const std::vector<double>& x) {
    ++result.evaluations;
    for (const auto& [p, v] : seen) {
      if (p == x) {
        ++result.repeated;
        return v;
      }
    }
    seen.emplace_back(x, f(x));
    return seen.back().second;
  };
  std::vector<double> start = clamp(x0);
  double step_fraction = o.initial_step;
  if (o.start_grid >= 2) {
    double best = eval(start);
    std::vector<int> index(n, 0);
    while (true) {
      std::vector<double> x(n);
      for (size_t i = 0; i < n; ++i) x[i] = lo[i] + (hi[i] - lo[i]) * index[i] / (o.start_grid - 1);
      if (const double v = eval(x); v < best) {
        best = v;
        start = x;
      }
      size_t i = 0;
      while (i < n && ++index[i] == o.start_grid) index[i++] = 0;
      if (i == n) break;
    }
    step_fraction = std::min(step_fraction, 0.5 / (o.start_grid - 1));
  }
  std::vector<std::vector<double>> simplex{start};
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> x = simplex[0];
    const double step = step_fraction * (hi[i] - lo[i]);
    x[i] += x[i] + step <= hi[i] ? step : -step;  // toward the side with room
    simplex.push_back(clamp(x));
  }
  std::vector<double> value;
  for (const auto& x : simplex) value.push_back(eval(x));
  std::vector<size_t> order(n + 1);
  while (true) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return value[a] < value[b]; });
    const size_t best = order.front(), worst = order.back(), second = order[n - 1];
    double extent = 0.0;
    for (const auto& x : simplex) {
      for (size_t i = 0; i < n; ++i) extent = std::max(extent, std::abs(x[i] - simplex[best][i]) / (hi[i] - lo[i]));
    }
    if (value[worst] - value[best] <= o.value_tolerance && extent <= o.extent_tolerance) {
      result.converged = true;
      break;
    }
    if (result.evaluations >= o.max_evaluations) break;
    std::vector<double> centroid(n, 0.0);
    for (size_t k : order) {
      if (k == worst) continue;
      for (size_t i = 0; i < n; ++i) centroid[i] += simplex[k][i] / static_cast<double>(n);
    }
    auto along = [&](double t) {  // centroid + t (centroid - worst)
      std::vector<double> x(n);
      for (size_t i = 0; i < n; ++i) x[i] = centroid[i] + t * (centroid[i] - simplex[worst][i]);
      return clamp(x);
    };
    const std::vector<double> reflected = along(1.0);
    const double fr = eval(reflected);
    if (fr < value[best]) {
      const std::vector<double> expanded = along(2.0);
      const double fe = result.evaluations < o.max_evaluations ? eval(expanded) : fr + 1.0;
      if (fe < fr) {
        simplex[worst] = expanded;
        value[worst] = fe;
      } else {
        simplex[worst] = reflected;
        value[worst] = fr;
      }
      continue;
    }
    if (fr < value[second]) {
      simplex[worst] = reflected;
      value[worst] = fr;
      continue;
    }
    if (result.evaluations >= o.max_evaluations) break;
    // Contract toward the better of the worst point and its reflection.
    const bool outside = fr < value[worst];
    const std::vector<double> contracted = along(outside ? 0.5 : -0.5);
    const double fc = eval(contracted);
    if (fc < (outside ? fr : value[worst])) {
      simplex[worst] = contracted;
      value[worst] = fc;
      continue;
    }
    for (size_t k : order) {  // shrink toward the best point
      if (k == best) continue;
      if (result.evaluations >= o.max_evaluations) break;
      for (size_t i = 0; i < n; ++i) simplex[k][i] = 0.5 * (simplex[k][i] + simplex[best][i]);
      value[k] = eval(simplex[k]);
    }
  }
  const size_t best = static_cast<size_t>(std::min_element(value.begin(), value.end()) - value.begin());
  result.x = simplex[best];
  result.value = value[best];
  return result;
}

}  // namespace sorter::engine::dem
