#include "engine/geometry/plate.h"

#include <cmath>
#include <string>

namespace sorter::engine::geometry {

Plate MakePlate(const Eigen::Vector3d& centre, const Eigen::Vector3d& u_dir, const Eigen::Vector3d& v_dir,
                double half_u, double half_v, PlateSides sides, WallProperties properties) {
  Plate p;
  p.centre = centre;
  p.u_axis = u_dir.normalized();
  // Gram-Schmidt so that a slightly skewed input still gives a rectangle, not a rhombus.
  p.v_axis = (v_dir - v_dir.dot(p.u_axis) * p.u_axis).normalized();
  p.half_u = half_u;
  p.half_v = half_v;
  p.sides = sides;
  p.properties = std::move(properties);
  return p;
}

Status ValidatePlate(const Plate& p) {
  const std::string who = "plate '" + p.properties.name + "' (id " + std::to_string(p.properties.id.value) + ")";
  if (!p.centre.allFinite() || !p.u_axis.allFinite() || !p.v_axis.allFinite() || !std::isfinite(p.half_u) ||
      !std::isfinite(p.half_v)) {
    return Status::InvalidArgument(who + ": non-finite centre, axis or half-extent");
  }
  constexpr double kTol = 1e-9;
  if (std::abs(p.u_axis.norm() - 1.0) > kTol || std::abs(p.v_axis.norm() - 1.0) > kTol) {
    return Status::InvalidArgument(who + ": u_axis and v_axis must be unit vectors");
  }
  if (std::abs(p.u_axis.dot(p.v_axis)) > kTol) {
    return Status::InvalidArgument(who + ": u_axis and v_axis must be orthogonal");
  }
  if (!(p.half_u > 0.0) || !(p.half_v > 0.0)) {
    return Status::InvalidArgument(who + ": half-extents must be > 0 (got " + std::to_string(p.half_u) + ", " +
                                   std::to_string(p.half_v) + ")");
  }
  return Status::Ok();
}

void PlateCorners(const Plate& p, Eigen::Vector3d corners[4]) {
  const Eigen::Vector3d du = p.half_u * p.u_axis, dv = p.half_v * p.v_axis;
  corners[0] = p.centre - du - dv;
  corners[1] = p.centre + du - dv;
  corners[2] = p.centre + du + dv;
  corners[3] = p.centre - du + dv;
}

Aabb PlateAabb(const Plate& p) {
  Eigen::Vector3d c[4];
  PlateCorners(p, c);
  Aabb b;
  for (const auto& x : c) b.Extend(x);
  return b;
}

}  // namespace sorter::engine::geometry
