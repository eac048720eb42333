// What every wall carries besides its shape: an id, a material name that the contact
// model looks up in the material-pair table (PHYSICS.md §3), and a surface velocity.
//
// The surface velocity is the velocity of the wall's material at the contact point while
// the wall's shape stays fixed: the belt is a plate that does not move but whose surface
// moves at (belt_velocity, 0, 0). The contact law uses it as the wall-side velocity in
// the relative velocity; it is not used to move the geometry.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace sorter::engine::geometry {

// Its own type so that a wall id is never mixed up with a particle or triangle index.
struct WallId {
  std::int32_t value = -1;
  friend bool operator==(WallId, WallId) = default;
};

struct WallProperties {
  WallId id;
  std::string name;      // for humans and logs, e.g. "belt", "chute"
  std::string material;  // key into the material-pair table, e.g. "conveyor_belt", "sorter_wall"
  Eigen::Vector3d surface_velocity = Eigen::Vector3d::Zero();  // m/s, see above
};

}  // namespace sorter::engine::geometry
