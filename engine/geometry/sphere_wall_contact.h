// Sphere-wall contact queries: the narrow phase between one sphere of a clump and a wall.
//
// A contact is reported when the sphere overlaps the wall (depth > 0; touching with zero
// depth is no contact, so a resting sphere does not flicker between force and no force
// from rounding). The normal is a unit vector from the wall toward the sphere centre,
// the direction in which the wall pushes; point is the closest point on the wall.
//
// Plates: see plate.h for one- and two-sided. When the centre lies exactly on the face
// the normal is the plate normal (two-sided: +normal, a fixed choice).
//
// Meshes: contacts are two-sided (an open belt surface can be touched from both sides).
// Rule against double contacts at shared edges and vertices ("Voronoi ownership"):
//  1. For every triangle whose box overlaps the sphere's, take the closest point q_t.
//  2. A face contact (q_t inside the triangle) is always kept.
//  3. An edge or vertex contact is kept only if q_t is a local closest point of the mesh:
//     every triangle that shares the feature (the neighbour across the edge, or the whole
//     fan of the vertex; a q_t within 1e-9 r of a corner counts as that vertex) is no
//     closer to the centre than |c - q_t| (tolerance 1e-9 r). Since those triangles all
//     contain q_t, equality means q_t is their closest point too. This drops the spurious
//     rim contact of triangle A when the centre is above the face of its neighbour B (at
//     a ridge, in a valley, or on a flat sheet) and the contact at an internal diagonal
//     when the sphere sits on a box edge.
//  4. Kept contacts whose points coincide (within 1e-9 r) are one contact: the one from
//     the lowest triangle index survives. So a sphere on the shared edge of two coplanar
//     triangles, or on a vertex shared by six, gets exactly one contact.
// Concave configurations (a sphere in a box corner touching three faces) keep one
// contact per face, as they should.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/geometry/plate.h"
#include "engine/geometry/triangle_mesh.h"

namespace sorter::engine::geometry {

struct WallContact {
  Eigen::Vector3d point;   // m, closest point on the wall
  Eigen::Vector3d normal;  // unit, from the wall toward the sphere centre
  double depth = 0.0;      // m, overlap radius - distance (> 0)
  WallId wall;
  std::int32_t triangle = -1;  // the owning mesh triangle, -1 for a plate
};

// True and *out filled when the sphere overlaps the plate.
bool SpherePlateContact(const Eigen::Vector3d& centre, double radius, const Plate& plate, WallContact* out);

// Contact with one triangle (a, b, c) whose unit normal is n, ignoring neighbours.
bool SphereTriangleContact(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                           WallContact* out);

// Appends the mesh's contacts (after the rule above) to *out; returns how many.
int SphereMeshContacts(const Eigen::Vector3d& centre, double radius, const TriangleMesh& mesh,
                       std::vector<WallContact>* out);

}  // namespace sorter::engine::geometry
