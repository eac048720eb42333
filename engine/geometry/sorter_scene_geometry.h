// The sorter's walls in 3D (PHYSICS.md §1), built from a plain config.
//
//  side view (x-z), y across the belt 0 .. belt_width:
//
//   z ^    chute (45 deg down toward +x)
//     |  `.
//     |    `.  lower edge (x = -0.50, z = 0.02)
//     |      `.
//     +=========================o---> x     belt surface z = 0, moving in +x
//   x = -0.554                   x = 0 (discharge edge, origin)
//
//  Side walls stand on both belt edges (y = 0 and y = belt_width) over the belt's length.
//
// Every wall is a plate (plate.h). The belt is one-sided (solid below); its surface moves
// at (belt_velocity, 0, 0) while its geometry stays put. The chute is one-sided with its
// free side up and downstream. The side walls are two-sided thin sheets: a particle that
// hops over one must not be pushed back through it.
//
// Not walls: the reject and accept containers, which the sorting run models as capture
// openings (engine/sorting/run/container_capture.h), and the feed inlet, a spawn region.
#pragma once

#include <string>
#include <vector>

#include "engine/geometry/plate.h"
#include "engine/geometry/status.h"
#include "engine/geometry/triangle_mesh.h"

namespace sorter::engine::geometry {

struct SorterSceneGeometryConfig {
  // Belt: x from -belt_length to 0, y from 0 to belt_width, surface at z = 0.
  double belt_length = 0.554;    // m, > 0. Default 0.554 (PHYSICS.md §1)
  double belt_width = 0.140;     // m, > 0. Default 0.140
  double belt_velocity = 1.1;    // m/s, along +x, >= 0. Default 1.1 (the seed's reference speed)
  std::string belt_material = "conveyor_belt";

  // Side walls along both belt edges, from z = 0 up.
  double side_wall_height = 0.05;  // m, > 0. Default 0.05 (our choice)
  std::string wall_material = "sorter_wall";  // side walls and chute

  // Chute (our choice, PHYSICS.md §1): a plate as wide as the belt, sloping down toward +x.
  double chute_length = 0.20;        // m along the slope, > 0. Default 0.20
  double chute_angle_deg = 45.0;     // deg below horizontal, in (0, 90). Default 45
  double chute_lower_edge_x = -0.50; // m. Default -0.50
  double chute_lower_edge_z = 0.02;  // m above the belt surface, >= 0. Default 0.02

  // Side walls along the chute as well (both sides, from the belt surface to
  // chute_side_wall_height above the chute's upper edge, over the chute's x range up to
  // the belt's side walls). Off by default: the transport study of docs/transport-fig8
  // ran without them and lost ~4 % of the 500 g/s feed over the chute's open sides; the
  // sorting run switches them on so that every fed particle reaches the belt.
  bool chute_side_walls = false;
  double chute_side_wall_height = 0.10;  // m above the chute's upper edge, > 0. Default 0.10
};

SorterSceneGeometryConfig DefaultSorterSceneGeometryConfig();

// All walls of a scene. Ids are unique across plates and meshes.
struct SceneWalls {
  std::vector<Plate> plates;
  std::vector<TriangleMesh> meshes;  // user STL geometry; empty for the default sorter
};

// Wall ids of the default sorter, in the order the builder appends them.
inline constexpr WallId kBeltWallId{0};
inline constexpr WallId kLeftSideWallId{1};   // y = 0
inline constexpr WallId kRightSideWallId{2};  // y = belt_width
inline constexpr WallId kChuteWallId{3};
inline constexpr WallId kLeftChuteSideWallId{4};   // only with chute_side_walls
inline constexpr WallId kRightChuteSideWallId{5};

// InvalidArgument naming the field when a value is outside its documented range.
Status BuildSorterSceneGeometry(const SorterSceneGeometryConfig& config, SceneWalls* out);

}  // namespace sorter::engine::geometry
