#include "engine/sorting/run/snapshot_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "engine/geometry/plate.h"
#include "engine/sorting/run/container_walls.h"

namespace sorter::engine::sorting {
namespace {

class SceneBuilder {
 public:
  explicit SceneBuilder(dem::SnapshotScene* scene) : s_(scene) {}

  void Quad(const std::string& part, const Eigen::Vector3d (&corners)[4]) {
    s_->quad_corners.insert(s_->quad_corners.end(), corners, corners + 4);
    s_->quad_part.push_back(PartIndex(part));
  }
  void Plate(const geometry::Plate& p) {
    Eigen::Vector3d corners[4];
    geometry::PlateCorners(p, corners);
    Quad(SnapshotPartOf(p.properties.name), corners);
  }

 private:
  int PartIndex(const std::string& part) {
    const auto it = std::find(s_->parts.begin(), s_->parts.end(), part);
    if (it != s_->parts.end()) return static_cast<int>(it - s_->parts.begin());
    s_->parts.push_back(part);
    return static_cast<int>(s_->parts.size()) - 1;
  }
  dem::SnapshotScene* s_;
};

void SampleJet(const fluid::NozzleBar& bar, dem::SnapshotScene* s) {
  const fluid::Aabb box = bar.CouplingBounds();
  const Eigen::Vector3d extent = box.max - box.min;
  if (!(extent.minCoeff() > 0.0)) return;
  const double h = extent.maxCoeff() / (kJetGridAxisPoints - 1);
  for (int a = 0; a < 3; ++a) {
    s->jet_dims[a] = std::max(2, static_cast<int>(std::ceil(extent[a] / h)) + 1);
    s->jet_origin[a] = box.min[a];
    s->jet_spacing[a] = extent[a] / (s->jet_dims[a] - 1);
  }
  const std::vector<double> open(static_cast<size_t>(bar.config().nozzle_count), 1.0);
  s->jet_velocity.assign(3 * static_cast<size_t>(s->jet_dims[0]) * s->jet_dims[1] * s->jet_dims[2], 0.0f);
  size_t k = 0;
  for (int z = 0; z < s->jet_dims[2]; ++z) {
    for (int y = 0; y < s->jet_dims[1]; ++y) {
      for (int x = 0; x < s->jet_dims[0]; ++x, k += 3) {
        const Eigen::Vector3d p = s->jet_origin + Eigen::Vector3d(x, y, z).cwiseProduct(s->jet_spacing);
        Eigen::Vector3d u = Eigen::Vector3d::Zero();
        if (!bar.AirVelocity(p, open.data(), &u)) continue;
        for (int a = 0; a < 3; ++a) s->jet_velocity[k + a] = static_cast<float>(u[a]);
      }
    }
  }
}

}  // namespace

std::string SnapshotPartOf(const std::string& name) {
  if (name.starts_with("reject_")) return "reject_container";
  if (name.starts_with("accept_")) return "accept_container";
  if (name.starts_with("chute_side_wall")) return "chute_side_wall";
  if (name.starts_with("side_wall")) return "side_wall";
  std::string part = name.empty() ? "wall" : name;
  for (char& c : part) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) c = '_';
  }
  return part;
}

dem::SnapshotScene BuildSortingSnapshotScene(const dem::DemModelConfig& model, const ContainerCaptureConfig& containers,
                                             bool containers_are_walls, const fluid::NozzleBar& bar) {
  dem::SnapshotScene scene;
  SceneBuilder b(&scene);
  for (const geometry::Plate& p : model.walls.plates) b.Plate(p);
  for (const geometry::TriangleMesh& mesh : model.walls.meshes) {
    const std::string part = SnapshotPartOf(mesh.properties.name);
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d corners[4] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]],
                                          mesh.vertices[t[2]]};
      b.Quad(part, corners);
    }
  }
  if (!containers_are_walls) {
    geometry::SceneWalls boxes;
    AppendContainerWalls(containers, "SW", 0, &boxes);
    for (const geometry::Plate& p : boxes.plates) b.Plate(p);
  }
  // Each outlet as a square across its slab (80 % of the pitch) and 4 mm along the bar's
  // normal in the x-z plane, n = (-sin beta, 0, cos beta).
  const fluid::NozzleBarConfig& c = bar.config();
  const double beta = c.jet_angle_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d n(-std::sin(beta), 0.0, std::cos(beta)), y = Eigen::Vector3d::UnitY();
  for (int k = 0; k < c.nozzle_count; ++k) {
    const Eigen::Vector3d o = bar.NozzleCentre(k), dy = 0.4 * c.pitch * y, dn = 2e-3 * n;
    scene.nozzle_corners.insert(scene.nozzle_corners.end(), {o - dy - dn, o + dy - dn, o + dy + dn, o - dy + dn});
  }
  SampleJet(bar, &scene);
  return scene;
}

}  // namespace sorter::engine::sorting
