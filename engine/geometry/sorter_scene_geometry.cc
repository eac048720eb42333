#include "engine/geometry/sorter_scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace sorter::engine::geometry {
namespace {

Status Positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    return Status::InvalidArgument(std::string(name) + " must be a finite value > 0 (got " + std::to_string(v) + ")");
  }
  return Status::Ok();
}

Status Validate(const SorterSceneGeometryConfig& c) {
  for (const auto& [v, name] : {std::pair{c.belt_length, "belt_length"}, std::pair{c.belt_width, "belt_width"},
                                std::pair{c.side_wall_height, "side_wall_height"},
                                std::pair{c.chute_length, "chute_length"}}) {
    if (Status s = Positive(v, name); !s.ok()) return s;
  }
  if (!std::isfinite(c.belt_velocity) || c.belt_velocity < 0.0) {
    return Status::InvalidArgument("belt_velocity must be finite and >= 0 m/s");
  }
  if (!std::isfinite(c.chute_angle_deg) || !(c.chute_angle_deg > 0.0 && c.chute_angle_deg < 90.0)) {
    return Status::InvalidArgument("chute_angle_deg must be in (0, 90)");
  }
  if (!std::isfinite(c.chute_lower_edge_x) || !std::isfinite(c.chute_lower_edge_z) || c.chute_lower_edge_z < 0.0) {
    return Status::InvalidArgument("chute_lower_edge_x must be finite and chute_lower_edge_z finite and >= 0");
  }
  if (c.chute_side_walls && (!std::isfinite(c.chute_side_wall_height) || !(c.chute_side_wall_height > 0.0))) {
    return Status::InvalidArgument("chute_side_wall_height must be a finite value > 0");
  }
  if (c.belt_material.empty() || c.wall_material.empty()) {
    return Status::InvalidArgument("belt_material and wall_material must be named");
  }
  return Status::Ok();
}

WallProperties Props(WallId id, const char* name, const std::string& material, const Eigen::Vector3d& v) {
  WallProperties p;
  p.id = id;
  p.name = name;
  p.material = material;
  p.surface_velocity = v;
  return p;
}

}  // namespace

SorterSceneGeometryConfig DefaultSorterSceneGeometryConfig() { return SorterSceneGeometryConfig{}; }

Status BuildSorterSceneGeometry(const SorterSceneGeometryConfig& c, SceneWalls* out) {
  if (Status s = Validate(c); !s.ok()) return s;
  SceneWalls w;
  const double hl = 0.5 * c.belt_length, hw = 0.5 * c.belt_width, hh = 0.5 * c.side_wall_height;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();

  // Belt: u = x, v = y gives normal +z (free side up).
  w.plates.push_back(MakePlate({-hl, hw, 0.0}, ex, ey, hl, hw, PlateSides::kOneSided,
                               Props(kBeltWallId, "belt", c.belt_material, c.belt_velocity * ex)));
  // Side walls: u = x and v = -z at y = 0, v = +z at y = W, so the normals (+y, -y) face
  // the belt. They are two-sided, so this only matters for readers and debug drawings.
  w.plates.push_back(MakePlate({-hl, 0.0, hh}, ex, -ez, hl, hh, PlateSides::kTwoSided,
                               Props(kLeftSideWallId, "side_wall_y0", c.wall_material, Eigen::Vector3d::Zero())));
  w.plates.push_back(MakePlate({-hl, c.belt_width, hh}, ex, ez, hl, hh, PlateSides::kTwoSided,
                               Props(kRightSideWallId, "side_wall_yW", c.wall_material, Eigen::Vector3d::Zero())));

  // Chute: downslope direction d = (cos a, 0, -sin a); u = d, v = y gives the normal
  // d x y = (sin a, 0, cos a): up and downstream, the side the feed slides on.
  const double a = c.chute_angle_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d down(std::cos(a), 0.0, -std::sin(a));
  const Eigen::Vector3d lower_mid(c.chute_lower_edge_x, hw, c.chute_lower_edge_z);
  w.plates.push_back(MakePlate(lower_mid - 0.5 * c.chute_length * down, down, ey, 0.5 * c.chute_length, hw,
                               PlateSides::kOneSided,
                               Props(kChuteWallId, "chute", c.wall_material, Eigen::Vector3d::Zero())));

  if (c.chute_side_walls) {
    // From the chute's upstream end to the belt side walls' upstream end (they overlap
    // the belt's walls where the chute reaches over the belt, which is harmless: both
    // are the same two-sided sheet material).
    const double x_lo = c.chute_lower_edge_x - c.chute_length * std::cos(a);
    const double x_hi = std::max(-c.belt_length, c.chute_lower_edge_x);
    const double z_hi = c.chute_lower_edge_z + c.chute_length * std::sin(a) + c.chute_side_wall_height;
    const double hx = 0.5 * (x_hi - x_lo), hz = 0.5 * z_hi, xm = 0.5 * (x_lo + x_hi);
    if (hx > 0.0) {
      w.plates.push_back(MakePlate({xm, 0.0, hz}, ex, -ez, hx, hz, PlateSides::kTwoSided,
                                   Props(kLeftChuteSideWallId, "chute_side_wall_y0", c.wall_material,
                                         Eigen::Vector3d::Zero())));
      w.plates.push_back(MakePlate({xm, c.belt_width, hz}, ex, ez, hx, hz, PlateSides::kTwoSided,
                                   Props(kRightChuteSideWallId, "chute_side_wall_yW", c.wall_material,
                                         Eigen::Vector3d::Zero())));
    }
  }
  // The containers are not walls: the sorting run catches particles at their openings
  // (engine/sorting/run/container_capture.h).
  for (const Plate& p : w.plates) {
    if (Status s = ValidatePlate(p); !s.ok()) return s;
  }
  *out = std::move(w);
  return Status::Ok();
}

}  // namespace sorter::engine::geometry
