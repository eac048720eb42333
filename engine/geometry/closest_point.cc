#include "engine/geometry/closest_point.h"

#include <algorithm>

namespace sorter::engine::geometry {

Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson §5.1.5, region by region. d1..d6 are projections of the point onto the edge
  // directions from each vertex; va, vb, vc are (scaled) barycentric coordinates.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleFeature::kVertexA};

  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleFeature::kVertexB};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleFeature::kEdgeAB};
  }

  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleFeature::kVertexC};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleFeature::kEdgeCA};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleFeature::kEdgeBC};
  }

  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle: not reachable for validated meshes, but stay
    // finite: the best of the three edges.
    const Eigen::Vector3d q0 = ClosestPointOnSegment(p, a, b), q1 = ClosestPointOnSegment(p, b, c),
                          q2 = ClosestPointOnSegment(p, c, a);
    const double e0 = (p - q0).squaredNorm(), e1 = (p - q1).squaredNorm(), e2 = (p - q2).squaredNorm();
    if (e0 <= e1 && e0 <= e2) return {q0, TriangleFeature::kEdgeAB};
    if (e1 <= e2) return {q1, TriangleFeature::kEdgeBC};
    return {q2, TriangleFeature::kEdgeCA};
  }
  const double denom = 1.0 / sum;
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, TriangleFeature::kFace};
}

Eigen::Vector3d ClosestPointOnPlate(const Eigen::Vector3d& p, const Plate& plate) {
  const Eigen::Vector3d d = p - plate.centre;
  const double s = std::clamp(d.dot(plate.u_axis), -plate.half_u, plate.half_u);
  const double t = std::clamp(d.dot(plate.v_axis), -plate.half_v, plate.half_v);
  return plate.centre + s * plate.u_axis + t * plate.v_axis;
}

}  // namespace sorter::engine::geometry
