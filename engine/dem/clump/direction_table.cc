#include "engine/dem/clump/direction_table.h"

#include <Eigen/LU>
#include <cassert>
#include <cmath>
#include <map>
#include <utility>

namespace sorter::engine {

DirectionTable DirectionTable::Icosphere(int subdivisions) {
  assert(subdivisions >= 0 && subdivisions <= 4);
  DirectionTable t;
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;  // golden ratio
  const double raw[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                             {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                             {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  for (const auto& v : raw) t.directions_.push_back(Eigen::Vector3d(v[0], v[1], v[2]).normalized());
  t.faces_ = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
              {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
              {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
              {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    // Each edge's midpoint is created once and shared by the two faces on that edge.
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      t.directions_.push_back((t.directions_[a] + t.directions_[b]).normalized());
      const int index = static_cast<int>(t.directions_.size()) - 1;
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(t.faces_.size() * 4);
    for (const auto& f : t.faces_) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    t.faces_ = std::move(finer);
  }
  t.face_inverse_.reserve(t.faces_.size());
  for (const auto& f : t.faces_) {
    Eigen::Matrix3d m;
    m << t.directions_[f[0]], t.directions_[f[1]], t.directions_[f[2]];
    t.face_inverse_.push_back(m.inverse());
  }
  return t;
}

void DirectionTable::Locate(const Eigen::Vector3d& d, std::array<int, 3>* vertices,
                            Eigen::Vector3d* weights) const {
  assert(d.squaredNorm() > 0.0);
  // The faces tile the sphere, so some face has all coefficients >= 0 (up to rounding on
  // a shared edge); keep the face whose smallest coefficient is largest, which is that
  // face even when rounding makes every candidate slightly negative.
  int best = 0;
  double best_min = -1e300;
  Eigen::Vector3d best_lambda = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const Eigen::Vector3d lambda = face_inverse_[i] * d;
    const double m = lambda.minCoeff();
    if (m > best_min) {
      best_min = m;
      best = static_cast<int>(i);
      best_lambda = lambda;
      if (m >= 0.0) break;
    }
  }
  const Eigen::Vector3d clipped = best_lambda.cwiseMax(0.0);
  *vertices = faces_[best];
  *weights = clipped / clipped.sum();
}

double DirectionTable::Interpolate(const std::vector<double>& values,
                                   const Eigen::Vector3d& d) const {
  assert(static_cast<int>(values.size()) == size());
  std::array<int, 3> v;
  Eigen::Vector3d w;
  Locate(d, &v, &w);
  return w[0] * values[v[0]] + w[1] * values[v[1]] + w[2] * values[v[2]];
}

}  // namespace sorter::engine
