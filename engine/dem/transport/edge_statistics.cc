#include "engine/dem/transport/edge_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter::engine::dem {

EdgeCounter::EdgeCounter(double edge_x, std::vector<int> material_of_shape, std::vector<double> mass_of_shape)
    : edge_x_(edge_x), material_of_shape_(std::move(material_of_shape)), mass_of_shape_(std::move(mass_of_shape)) {}

void EdgeCounter::Observe(const DemWorld& world, std::vector<EdgeCrossing>* out) {
  const DemState& s = world.state();
  for (size_t c = 0; c < s.size(); ++c) {
    const uint32_t id = s.id[c];
    if (id >= crossed_.size()) {
      crossed_.resize(static_cast<size_t>(id) + 1024, 0);
      upstream_.resize(crossed_.size(), 0);
    }
    if (crossed_[id]) continue;
    if (s.position[c].x() < edge_x_) {
      upstream_[id] = 1;
    } else if (upstream_[id]) {
      crossed_[id] = 1;
      out->push_back({s.time, id, material_of_shape_[s.shape[c]], mass_of_shape_[s.shape[c]], s.velocity[c]});
    }
  }
}

void EdgeCounter::SaveState(StateWriter* w) const {
  w->Section("edge_counter");
  w->PodVector(crossed_);
  w->PodVector(upstream_);
}

bool EdgeCounter::LoadState(StateReader* r) {
  std::vector<char> crossed, upstream;
  if (!r->Section("edge_counter") || !r->PodVector(&crossed) || !r->PodVector(&upstream)) return false;
  if (crossed.size() != upstream.size()) return r->Fail("the edge counter's tables differ in length");
  crossed_ = std::move(crossed);
  upstream_ = std::move(upstream);
  return true;
}

SampleSummary Summarise(std::vector<double> v) {
  SampleSummary s;
  s.count = static_cast<long long>(v.size());
  if (v.empty()) {
    s.mean = s.std = s.p05 = s.p95 = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(sq / static_cast<double>(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  // Linear interpolation between order statistics (type 7, numpy's default).
  auto quantile = [&](double q) {
    const double h = q * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.p05 = quantile(0.05);
  s.p95 = quantile(0.95);
  return s;
}

}  // namespace sorter::engine::dem
