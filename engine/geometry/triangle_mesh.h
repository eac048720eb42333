// A triangle mesh wall (a user's own belt, chute or container, usually from STL).
//
// Built once from either an indexed list or a triangle soup (STL stores every corner
// separately; the soup is welded into shared vertices first, otherwise no two triangles
// would be neighbours and every shared edge would look open). After building, the mesh
// is immutable and carries what the contact query needs:
//  - per-triangle unit normals, from the winding (right-hand rule; counterclockwise seen
//    from the outside for a closed mesh). STL's stored normals are ignored: they are often
//    zero or stale in exported files, the winding is what CAD tools keep right.
//  - edge adjacency: for edge k of triangle t (corner k -> corner k+1), the triangle on
//    the other side, kOpenEdge when there is none (a boundary of an open surface), or
//    kNonManifoldEdge when three or more triangles share it.
//  - vertex -> triangle fans (CSR), for the vertex rule of the mesh contact.
//  - per-triangle boxes for the broad phase inside the mesh.
//
// Validation (all errors name the triangle index, 0-based, in input order; welding does
// not reorder triangles): non-finite coordinates, indices out of range, degenerate
// triangles (area below min_triangle_area, including corners welded together), and,
// when require_closed is set, open or non-manifold edges. Belts and plates may be open
// surfaces; containers and obstacles that must hold particles should be closed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <array>
#include <cstdint>
#include <vector>

#include "engine/geometry/aabb.h"
#include "engine/geometry/status.h"
#include "engine/geometry/wall.h"

namespace sorter::engine::geometry {

inline constexpr std::int32_t kOpenEdge = -1;
inline constexpr std::int32_t kNonManifoldEdge = -2;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;                    // m
  std::vector<std::array<std::int32_t, 3>> triangles;       // vertex indices
  std::vector<Eigen::Vector3d> normals;                     // unit, one per triangle
  std::vector<std::array<std::int32_t, 3>> edge_neighbours;  // see above
  std::vector<std::int32_t> vertex_fan_offsets;             // size vertices + 1
  std::vector<std::int32_t> vertex_fans;                    // triangle indices
  std::vector<Aabb> triangle_boxes;
  Aabb bounds;
  std::int32_t open_edge_count = 0;
  std::int32_t non_manifold_edge_count = 0;
  WallProperties properties;

  bool closed() const { return open_edge_count == 0 && non_manifold_edge_count == 0; }
};

// STL-style triangles with unshared corners, in m.
using TriangleSoup = std::vector<std::array<Eigen::Vector3d, 3>>;

struct MeshBuildOptions {
  // m; soup corners closer than this become one vertex. Default 1e-9 m: far below any
  // particle (mm) yet above the rounding of a float STL coordinate near 1 m (~6e-8 m
  // relative is float's epsilon, so files written from doubles need a larger value:
  // REQUIRES > 0). Used by BuildMeshFromSoup only.
  double weld_tolerance = 1e-9;
  // m^2; a triangle whose area is below this is refused as degenerate. Default 1e-12 m^2
  // (a 1 um x 2 um sliver).
  double min_triangle_area = 1e-12;
  // Refuse meshes with open or non-manifold edges. Default false (belts, plates).
  bool require_closed = false;
};

MeshBuildOptions DefaultMeshBuildOptions();

// Welds the soup (see weld_tolerance) and builds the mesh. Welding is deterministic: a
// corner joins the first-created vertex within the tolerance.
Status BuildMeshFromSoup(const TriangleSoup& soup, const MeshBuildOptions& options, WallProperties properties,
                         TriangleMesh* out);

// Builds from shared vertices as given (no welding).
Status BuildMesh(std::vector<Eigen::Vector3d> vertices, std::vector<std::array<std::int32_t, 3>> triangles,
                 const MeshBuildOptions& options, WallProperties properties, TriangleMesh* out);

// Triangles around vertex v.
inline const std::int32_t* FanBegin(const TriangleMesh& m, std::int32_t v) {
  return m.vertex_fans.data() + m.vertex_fan_offsets[v];
}
inline const std::int32_t* FanEnd(const TriangleMesh& m, std::int32_t v) {
  return m.vertex_fans.data() + m.vertex_fan_offsets[v + 1];
}

}  // namespace sorter::engine::geometry
