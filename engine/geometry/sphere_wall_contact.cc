#include "engine/geometry/sphere_wall_contact.h"

#include <cmath>

#include "engine/geometry/aabb.h"
#include "engine/geometry/closest_point.h"

namespace sorter::engine::geometry {
namespace {

// From a closest point q and a fallback normal (used when the centre lies on the wall).
bool MakeContact(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& q,
                 const Eigen::Vector3d& fallback_normal, WallContact* out) {
  const Eigen::Vector3d d = centre - q;
  const double dist = d.norm();
  if (!(dist < radius)) return false;
  out->point = q;
  out->normal = dist > 0.0 ? Eigen::Vector3d(d / dist) : fallback_normal;
  out->depth = radius - dist;
  return true;
}

struct Candidate {
  WallContact contact;
  double distance;
  TriangleFeature feature;
};

std::int32_t LocalVertex(TriangleFeature f) {
  switch (f) {
    case TriangleFeature::kVertexA: return 0;
    case TriangleFeature::kVertexB: return 1;
    case TriangleFeature::kVertexC: return 2;
    default: return -1;
  }
}
std::int32_t LocalEdge(TriangleFeature f) {
  switch (f) {
    case TriangleFeature::kEdgeAB: return 0;
    case TriangleFeature::kEdgeBC: return 1;
    case TriangleFeature::kEdgeCA: return 2;
    default: return -1;
  }
}

double DistanceToTriangle(const Eigen::Vector3d& p, const TriangleMesh& m, std::int32_t t) {
  const auto& tri = m.triangles[t];
  return (p - ClosestPointOnTriangle(p, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]).point).norm();
}

// Step 3 of the rule in the header.
bool IsLocalClosest(const Eigen::Vector3d& centre, const TriangleMesh& m, std::int32_t t, const Candidate& c,
                    double tol) {
  const auto& tri = m.triangles[t];
  std::int32_t vertex = -1;
  const std::int32_t lv = LocalVertex(c.feature);
  if (lv >= 0) vertex = tri[lv];
  // An edge point within rounding of a corner: the corner's fan is its neighbourhood.
  for (int k = 0; k < 3 && vertex < 0; ++k) {
    if ((m.vertices[tri[k]] - c.contact.point).norm() <= tol) vertex = tri[k];
  }
  if (vertex >= 0) {
    for (const std::int32_t* it = FanBegin(m, vertex); it != FanEnd(m, vertex); ++it) {
      if (*it != t && DistanceToTriangle(centre, m, *it) < c.distance - tol) return false;
    }
    return true;
  }
  const std::int32_t nb = m.edge_neighbours[t][LocalEdge(c.feature)];
  // Open edge: the rim itself is the closest feature. Non-manifold: the sheets are
  // checked as separate surfaces; step 4 merges their coincident contacts.
  if (nb < 0) return true;
  return !(DistanceToTriangle(centre, m, nb) < c.distance - tol);
}

}  // namespace

bool SpherePlateContact(const Eigen::Vector3d& centre, double radius, const Plate& plate, WallContact* out) {
  const Eigen::Vector3d n = plate.Normal();
  const double h = (centre - plate.centre).dot(n);  // signed height above the face
  const Eigen::Vector3d q = ClosestPointOnPlate(centre, plate);
  out->wall = plate.properties.id;
  out->triangle = -1;
  if (plate.sides == PlateSides::kOneSided && h <= 0.0) {
    // Behind a one-sided face: only the face pushes (out along +n), and only for a
    // centre less than one radius deep; the rim never pulls a sphere from behind.
    const Eigen::Vector3d in_plane = centre - h * n;
    if (!(h > -radius) || (ClosestPointOnPlate(in_plane, plate) - in_plane).squaredNorm() > 0.0) return false;
    out->point = in_plane;
    out->normal = n;
    out->depth = radius - h;
    return true;
  }
  const Eigen::Vector3d fallback = h < 0.0 ? Eigen::Vector3d(-n) : n;
  return MakeContact(centre, radius, q, fallback, out);
}

bool SphereTriangleContact(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                           WallContact* out) {
  const TriangleClosestPoint cp = ClosestPointOnTriangle(centre, a, b, c);
  out->triangle = -1;
  return MakeContact(centre, radius, cp.point, n, out);
}

int SphereMeshContacts(const Eigen::Vector3d& centre, double radius, const TriangleMesh& mesh,
                       std::vector<WallContact>* out) {
  const Aabb sphere_box = SphereAabb(centre, radius);
  if (!mesh.bounds.Overlaps(sphere_box)) return 0;
  // Candidates in increasing triangle index: step 4 keeps the first of coincident points.
  std::vector<Candidate> candidates;
  const auto nt = static_cast<std::int32_t>(mesh.triangles.size());
  for (std::int32_t t = 0; t < nt; ++t) {
    if (!mesh.triangle_boxes[t].Overlaps(sphere_box)) continue;
    const auto& tri = mesh.triangles[t];
    const TriangleClosestPoint cp =
        ClosestPointOnTriangle(centre, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
    Candidate c;
    if (!MakeContact(centre, radius, cp.point, mesh.normals[t], &c.contact)) continue;
    c.contact.wall = mesh.properties.id;
    c.contact.triangle = t;
    c.distance = radius - c.contact.depth;
    c.feature = cp.feature;
    candidates.push_back(c);
  }
  const double tol = 1e-9 * radius;
  const std::size_t first = out->size();
  for (const Candidate& c : candidates) {
    const std::int32_t t = c.contact.triangle;
    if (c.feature != TriangleFeature::kFace && !IsLocalClosest(centre, mesh, t, c, tol)) continue;
    bool duplicate = false;
    for (std::size_t i = first; i < out->size() && !duplicate; ++i) {
      duplicate = ((*out)[i].point - c.contact.point).norm() <= tol;
    }
    if (!duplicate) out->push_back(c.contact);
  }
  return static_cast<int>(out->size() - first);
}

}  // namespace sorter::engine::geometry
