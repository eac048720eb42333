// The rotating drum as fixed walls with moving surfaces.
//
// A DemModel's walls do not move, but each carries a surface velocity that the contact
// law uses as the wall-side velocity (geometry/wall.h; the belt works this way). The
// drum is a regular polygon of N plates around its axis (along +y), each tangent to the
// circle of radius R at its middle and moving along itself at the rim speed omega R:
// exactly omega x r at the plate's middle, and the velocity of a belt wrapped around the
// polygon everywhere else (the true rigid rotation would add a small normal component
// off the middle, which a fixed plate cannot have). N = 48 keeps the polygon within
// R (1 - cos(pi/48)) = 0.2 % of R of the circle.
//
//   x-z plane, omega > 0 about +y:
//         ___
//       /     \      plates' normals point to the axis
//  up ^|   +   |v    surface velocity = omega e_y x (plate middle - axis):
//       \_____/      at -x the mantle moves up (+z), at +x down; the bed rises at -x
//
// End caps: the lab's caps turn with the drum, but a flat cap cannot carry the rotating
// velocity field omega x r (one surface velocity per wall). A fixed cap with the wall's
// friction would brake the bed instead, so the caps are a material of their own
// ("drum_end"), frictionless by default: the bed's depth along the axis is then bounded
// without being dragged by a standing wall.
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/geometry/sorter_scene_geometry.h"

namespace sorter::engine::dem {

inline constexpr const char* kDrumEndMaterial = "drum_end";

struct DrumWallsConfig {
  double radius = 0.0;          // m, R
  double depth = 0.0;           // m, along y from 0 to depth
  int segments = 48;            // N
  double omega = 0.0;           // rad/s about +y
  Eigen::Vector2d axis_xz = Eigen::Vector2d::Zero();  // m
  std::string wall_material;    // the drum's mantle (pair table code)
};

// The N mantle plates (ids 0..N-1) and the two end caps (ids N, N+1).
geometry::SceneWalls BuildDrumWalls(const DrumWallsConfig& config);

}  // namespace sorter::engine::dem
