// Closest points on wall primitives: the narrow phase's geometry, without contact logic.
//
// The triangle query is Ericson's ClosestPtPointTriangle ("Real-Time Collision
// Detection", 2005, §5.1.5): it tests the point against the Voronoi regions of the three
// vertices, then the three edges, and only then projects onto the face, using
// barycentric-style dot products, so no square roots and no division unless the point
// is in an edge or the face region. It also reports which region (feature) the point
// was in, which the mesh contact uses to avoid double contacts at shared edges/vertices.
#pragma once

#include <Eigen/Core>

#include "engine/geometry/plate.h"

namespace sorter::engine::geometry {

enum class TriangleFeature { kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA, kFace };

struct TriangleClosestPoint {
  Eigen::Vector3d point;  // m
  TriangleFeature feature;
};

// Closest point to p on triangle (a, b, c). REQUIRES: a non-degenerate triangle (the
// mesh builder refuses degenerate ones); for a degenerate one the result is still a
// point of the triangle's edges, never NaN.
TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Closest point to p on the segment [a, b].
Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Closest point to p on the (filled) rectangle: clamp the in-plane coordinates.
Eigen::Vector3d ClosestPointOnPlate(const Eigen::Vector3d& p, const Plate& plate);

}  // namespace sorter::engine::geometry
