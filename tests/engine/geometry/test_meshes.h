// Small meshes shared by the geometry tests.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/geometry/triangle_mesh.h"

namespace sorter::engine::geometry::testing {

// The unit cube [0, side]^3 as 12 triangles with unshared corners (as in an STL file),
// wound counterclockwise seen from outside.
inline TriangleSoup CubeSoup(double side = 1.0) {
  const auto v = [side](int i) {
    return Eigen::Vector3d(side * (i & 1), side * ((i >> 1) & 1), side * ((i >> 2) & 1));
  };
  // Each face as a quad (corner indices), split along its first diagonal.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  TriangleSoup soup;
  const Eigen::Vector3d centre = Eigen::Vector3d::Constant(0.5 * side);
  for (const auto& q : quads) {
    for (const auto& tri : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      std::array<Eigen::Vector3d, 3> t = {v(tri[0]), v(tri[1]), v(tri[2])};
      const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
      if (n.dot(t[0] - centre) < 0.0) std::swap(t[1], t[2]);  // make it face outward
      soup.push_back(t);
    }
  }
  return soup;
}

// A flat fan of `n` triangles around the origin in z = 0 (apex_z lifts the centre vertex).
inline void Fan(int n, double apex_z, std::vector<Eigen::Vector3d>* vertices,
                std::vector<std::array<std::int32_t, 3>>* triangles) {
  vertices->assign(1, Eigen::Vector3d(0, 0, apex_z));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    vertices->emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  triangles->clear();
  for (int k = 0; k < n; ++k) triangles->push_back({0, 1 + k, 1 + (k + 1) % n});
}

}  // namespace sorter::engine::geometry::testing
