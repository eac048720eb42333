#include "engine/dem/calibration/drum_walls.h"

#include <cmath>
#include <numbers>

namespace sorter::engine::dem {

geometry::SceneWalls BuildDrumWalls(const DrumWallsConfig& c) {
  geometry::SceneWalls walls;
  const Eigen::Vector3d axis(c.axis_xz.x(), 0.5 * c.depth, c.axis_xz.y());
  const Eigen::Vector3d omega(0.0, c.omega, 0.0);
  const double half_chord = c.radius * std::tan(std::numbers::pi / c.segments);
  for (int k = 0; k < c.segments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / c.segments;
    const Eigen::Vector3d radial(std::cos(phi), 0.0, std::sin(phi));
    const Eigen::Vector3d middle = axis + c.radius * radial;
    // (e_y x radial) x (-e_y) = -radial: the normal points to the axis.
    const Eigen::Vector3d u = Eigen::Vector3d::UnitY().cross(radial);  // tangential, counterclockwise
    geometry::WallProperties props;
    props.id = geometry::WallId{k};
    props.name = "drum/" + std::to_string(k);
    props.material = c.wall_material;
    props.surface_velocity = omega.cross(middle - axis);
    // Slightly longer than the chord so that neighbouring plates close the corner.
    walls.plates.push_back(geometry::MakePlate(middle, u, -Eigen::Vector3d::UnitY(), half_chord * 1.001,
                                               0.5 * c.depth, geometry::PlateSides::kOneSided, props));
  }
  for (int side = 0; side < 2; ++side) {
    geometry::WallProperties props;
    props.id = geometry::WallId{c.segments + side};
    props.name = side == 0 ? "drum/end_front" : "drum/end_back";
    props.material = kDrumEndMaterial;
    const double y = side == 0 ? 0.0 : c.depth;
    // Normal +y at y = 0, -y at y = depth: u x v = normal.
    const Eigen::Vector3d v = side == 0 ? Eigen::Vector3d(0.0, 0.0, -1.0) : Eigen::Vector3d::UnitZ();
    walls.plates.push_back(geometry::MakePlate(Eigen::Vector3d(axis.x(), y, axis.z()), Eigen::Vector3d::UnitX(), v,
                                               c.radius * 1.05, c.radius * 1.05, geometry::PlateSides::kOneSided,
                                               props));
  }
  return walls;
}

}  // namespace sorter::engine::dem
