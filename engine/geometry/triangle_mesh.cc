#include "engine/geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <unordered_map>

namespace sorter::engine::geometry {
namespace {

std::string Fmt(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

struct CellKey {
  std::int64_t x, y, z;
  friend bool operator==(const CellKey&, const CellKey&) = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// A vertex is stored in the cell of size `tol` that holds it; a corner within `tol` of
// it then lies in the same or an adjacent cell, so 27 cells are enough to search.
class Welder {
 public:
  explicit Welder(double tol) : tol_(tol) {}

  std::int32_t Add(const Eigen::Vector3d& p, std::vector<Eigen::Vector3d>* vertices) {
    const CellKey c = Cell(p);
    std::int32_t best = -1;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == cells_.end()) continue;
          for (std::int32_t v : it->second) {
            // The lowest index wins so that the result does not depend on hash order.
            if ((best < 0 || v < best) && ((*vertices)[v] - p).norm() <= tol_) best = v;
          }
        }
    if (best >= 0) return best;
    const auto id = static_cast<std::int32_t>(vertices->size());
    vertices->push_back(p);
    cells_[c].push_back(id);
    return id;
  }

 private:
  CellKey Cell(const Eigen::Vector3d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / tol_)), static_cast<std::int64_t>(std::floor(p.y() / tol_)),
            static_cast<std::int64_t>(std::floor(p.z() / tol_))};
  }
  double tol_;
  std::unordered_map<CellKey, std::vector<std::int32_t>, CellHash> cells_;
};

struct EdgeUse {
  std::int32_t lo, hi;  // vertex indices, lo < hi
  std::int32_t triangle;
  std::int32_t local;   // edge k: corner k -> corner k+1
};

}  // namespace

MeshBuildOptions DefaultMeshBuildOptions() { return MeshBuildOptions{}; }

Status BuildMeshFromSoup(const TriangleSoup& soup, const MeshBuildOptions& options, WallProperties properties,
                         TriangleMesh* out) {
  if (!(options.weld_tolerance > 0.0) || !std::isfinite(options.weld_tolerance)) {
    return Status::InvalidArgument("weld_tolerance must be a finite value > 0 m");
  }
  // Cell coordinates must fit an int64 comfortably.
  constexpr double kMaxCells = 1e15;
  for (std::size_t t = 0; t < soup.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = soup[t][k];
      if (!p.allFinite()) {
        return Status::InvalidArgument("triangle " + std::to_string(t) + ": corner " + std::to_string(k) +
                                       " has a non-finite coordinate");
      }
      if (p.cwiseAbs().maxCoeff() / options.weld_tolerance > kMaxCells) {
        return Status::InvalidArgument("triangle " + std::to_string(t) + ": corner " + Fmt(p) +
                                       " is too far from the origin for weld_tolerance " +
                                       std::to_string(options.weld_tolerance) + " m");
      }
    }
  }
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles(soup.size());
  Welder welder(options.weld_tolerance);
  for (std::size_t t = 0; t < soup.size(); ++t) {
    for (int k = 0; k < 3; ++k) triangles[t][k] = welder.Add(soup[t][k], &vertices);
  }
  return BuildMesh(std::move(vertices), std::move(triangles), options, std::move(properties), out);
}

Status BuildMesh(std::vector<Eigen::Vector3d> vertices, std::vector<std::array<std::int32_t, 3>> triangles,
                 const MeshBuildOptions& options, WallProperties properties, TriangleMesh* out) {
  const auto nv = static_cast<std::int32_t>(vertices.size());
  if (triangles.empty()) return Status::InvalidArgument("mesh has no triangles");
  if (triangles.size() > static_cast<std::size_t>(INT32_MAX / 3)) return Status::InvalidArgument("mesh too large");
  for (std::int32_t v = 0; v < nv; ++v) {
    if (!vertices[v].allFinite()) {
      return Status::InvalidArgument("vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  TriangleMesh m;
  const auto nt = static_cast<std::int32_t>(triangles.size());
  m.normals.resize(nt);
  m.triangle_boxes.resize(nt);
  for (std::int32_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nv) {
        return Status::InvalidArgument("triangle " + std::to_string(t) + ": vertex index " + std::to_string(tri[k]) +
                                       " out of range [0, " + std::to_string(nv) + ")");
      }
    }
    const Eigen::Vector3d &a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area = 0.5 * n.norm();
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] || !(area >= options.min_triangle_area)) {
      std::ostringstream s;
      s << "triangle " << t << " is degenerate: area " << area << " m^2 < min_triangle_area "
        << options.min_triangle_area << " m^2 (corners " << Fmt(a) << ", " << Fmt(b) << ", " << Fmt(c) << ")";
      return Status::InvalidArgument(s.str());
    }
    m.normals[t] = n / n.norm();
    Aabb box;
    box.Extend(a);
    box.Extend(b);
    box.Extend(c);
    m.triangle_boxes[t] = box;
    m.bounds.Extend(box);
  }

  // Edge adjacency by sorting all edge uses on their (lo, hi) vertex pair: deterministic
  // and O(n log n).
  std::vector<EdgeUse> uses;
  uses.reserve(3 * static_cast<std::size_t>(nt));
  for (std::int32_t t = 0; t < nt; ++t) {
    for (std::int32_t k = 0; k < 3; ++k) {
      const std::int32_t i = triangles[t][k], j = triangles[t][(k + 1) % 3];
      uses.push_back({std::min(i, j), std::max(i, j), t, k});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.triangle != y.triangle ? x.triangle < y.triangle : x.local < y.local;
  });
  m.edge_neighbours.assign(nt, {kOpenEdge, kOpenEdge, kOpenEdge});
  std::string first_open, first_non_manifold;
  for (std::size_t g = 0; g < uses.size();) {
    std::size_t e = g;
    while (e < uses.size() && uses[e].lo == uses[g].lo && uses[e].hi == uses[g].hi) ++e;
    const std::size_t count = e - g;
    const EdgeUse& u = uses[g];
    const std::string where = "edge " + std::to_string(u.local) + " of triangle " + std::to_string(u.triangle) +
                              " (vertices " + std::to_string(u.lo) + "-" + std::to_string(u.hi) + ", " +
                              Fmt(vertices[u.lo]) + " to " + Fmt(vertices[u.hi]) + ")";
    if (count == 1) {
      ++m.open_edge_count;
      if (first_open.empty()) first_open = where;
    } else if (count == 2) {
      m.edge_neighbours[uses[g].triangle][uses[g].local] = uses[g + 1].triangle;
      m.edge_neighbours[uses[g + 1].triangle][uses[g + 1].local] = uses[g].triangle;
    } else {
      ++m.non_manifold_edge_count;
      if (first_non_manifold.empty()) first_non_manifold = where + " is shared by " + std::to_string(count) + " triangles";
      for (std::size_t i = g; i < e; ++i) m.edge_neighbours[uses[i].triangle][uses[i].local] = kNonManifoldEdge;
    }
    g = e;
  }
  if (options.require_closed && m.open_edge_count > 0) {
    return Status::InvalidArgument("mesh is open but must be closed: " + first_open +
                                   " is used by only one triangle; " + std::to_string(m.open_edge_count) +
                                   " open edge(s) in total");
  }
  if (options.require_closed && m.non_manifold_edge_count > 0) {
    return Status::InvalidArgument("mesh must be closed and manifold: " + first_non_manifold + "; " +
                                   std::to_string(m.non_manifold_edge_count) + " non-manifold edge(s) in total");
  }

  // Vertex fans (CSR), triangles in increasing index order.
  m.vertex_fan_offsets.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& tri : triangles)
    for (std::int32_t v : tri) ++m.vertex_fan_offsets[v + 1];
  for (std::int32_t v = 0; v < nv; ++v) m.vertex_fan_offsets[v + 1] += m.vertex_fan_offsets[v];
  m.vertex_fans.resize(m.vertex_fan_offsets[nv]);
  std::vector<std::int32_t> fill(m.vertex_fan_offsets.begin(), m.vertex_fan_offsets.end() - 1);
  for (std::int32_t t = 0; t < nt; ++t)
    for (std::int32_t v : triangles[t]) m.vertex_fans[fill[v]++] = t;

  m.vertices = std::move(vertices);
  m.triangles = std::move(triangles);
  m.properties = std::move(properties);
  *out = std::move(m);
  return Status::Ok();
}

}  // namespace sorter::engine::geometry
