// Axis-aligned bounding boxes for the broad phase: a sphere is only tested against a wall
// (or a mesh triangle) whose box overlaps the sphere's box. Boxes are closed sets, so a
// sphere that exactly touches a wall still reaches the narrow phase.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace sorter::engine::geometry {

struct Aabb {
  // m. The empty box has min > max so that the first Extend() sets both corners.
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }

  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  // Grow by margin (m) on every side, e.g. a Verlet skin.
  Aabb Inflated(double margin) const {
    Aabb b = *this;
    b.min.array() -= margin;
    b.max.array() += margin;
    return b;
  }
  bool Overlaps(const Aabb& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
  bool Contains(const Eigen::Vector3d& p) const {
    return (min.array() <= p.array()).all() && (p.array() <= max.array()).all();
  }
};

inline Aabb SphereAabb(const Eigen::Vector3d& centre, double radius) {
  Aabb b;
  b.min = centre.array() - radius;
  b.max = centre.array() + radius;
  return b;
}

}  // namespace sorter::engine::geometry
