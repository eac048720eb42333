#include "scenario/scene_validation.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "engine/dem/transport/dem_settings.h"
#include "engine/dem/contact/material_pairs.h"
#include "scenario/dem_settings_validation.h"
#include "scenario/transport_validation.h"

namespace sorter::scenario {
namespace {

double DefaultTimeStep() {  // s, the engine's default
  static const double v = engine::dem::DemSettings{}.time_step;
  return v;
}

bool IsShapeName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char ch : s) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.' || ch == ':';
    if (!ok) return false;
  }
  return true;
}

bool Finite(const v1::Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
double Norm(const v1::Vector3& v) { return std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z()); }

void CheckVector(Checker& c, const std::string& path, const v1::Vector3& v, double max_norm, const char* unit) {
  if (!Finite(v)) {
    c.Fail(path, "components must be finite");
  } else if (Norm(v) > max_norm) {
    c.Fail(path, std::string("length must be at most ") + Num(max_norm) + " " + unit + ", got " + Num(Norm(v)));
  }
}

void CheckOrientation(Checker& c, const std::string& path, const v1::Orientation& o) {
  if (o.has_quaternion()) {
    const v1::Quaternion& q = o.quaternion();
    const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    if (!std::isfinite(n) || !(n > 1e-12)) c.Fail(Field(path, "quaternion"), "must be finite and not all zero");
  } else if (o.has_axis_angle()) {
    const std::string p = Field(path, "axis_angle");
    if (!Finite(o.axis_angle().axis()) || !(Norm(o.axis_angle().axis()) > 1e-12)) {
      c.Fail(Field(p, "axis"), "must be finite and non-zero");
    }
    c.Real(Field(p, "angle_deg"), o.axis_angle().angle_deg(), CC(-360, 360), "deg");
  }
}

// A wall's material joins `walls` when it is a valid name.
void CheckWall(Checker& c, const std::string& path, const v1::SceneWall& w, std::set<std::string>* walls) {
  c.Text(Field(path, "name"), w.name(), 64);
  if (!IsMaterialName(w.material())) {
    c.Fail(Field(path, "material"), "must match [A-Za-z0-9_-]{1,64}, got \"" + w.material().substr(0, 80) + "\"");
  } else {
    walls->insert(w.material());
  }
  CheckVector(c, Field(path, "surface_velocity"), w.surface_velocity(), 1e3, "m/s");
}

void CheckShape(Checker& c, const std::string& p, const v1::SceneShape& s, std::set<std::string>* particle_materials) {
  if (!IsShapeName(s.name())) c.Fail(Field(p, "name"), "must match [A-Za-z0-9_.:-]{1,64}, got \"" + s.name().substr(0, 80) + "\"");
  if (!IsMaterialName(s.material())) {
    c.Fail(Field(p, "material"), "must match [A-Za-z0-9_-]{1,64}, got \"" + s.material().substr(0, 80) + "\"");
  } else {
    particle_materials->insert(s.material());
  }
  if (s.has_density()) c.Real(Field(p, "density"), s.density(), OC(0, 1e5), "kg/m^3");
  const bool spheres = s.spheres_size() > 0, library = !s.library_template().empty();
  if (spheres == library) {
    c.Fail(p, "give exactly one of spheres and library_template");
    return;
  }
  if (library) {
    const std::string& t = s.library_template();
    const size_t colon = t.find(':');
    const std::string lib = colon == std::string::npos ? "" : t.substr(0, colon);
    bool known = false;
    std::string allowed;
    for (const std::string& n : BuiltinClumpLibraryNamesForValidation()) {
      known |= n == lib;
      allowed += (allowed.empty() ? "" : ", ") + n;
    }
    if (colon == std::string::npos || colon + 1 == t.size()) {
      c.Fail(Field(p, "library_template"), "must be \"<library>:<template>\", e.g. \"brick:brick_c0_s0\", got \"" +
                                               t.substr(0, 80) + "\"");
    } else if (!known) {
      c.Fail(Field(p, "library_template"), "unknown clump library \"" + lib.substr(0, 80) + "\"; built-in: " + allowed);
    }
    return;
  }
  if (!s.has_density()) c.Fail(Field(p, "density"), "required for a shape given by spheres");
  const std::string sp = Field(p, "spheres");
  if (!c.MaxSize(sp, s.spheres_size(), 20, "spheres")) return;
  for (int i = 0; i < s.spheres_size(); ++i) {
    const v1::SceneSphere& q = s.spheres(i);
    const std::string path = Index(sp, i);
    c.Real(Field(path, "x"), q.x(), CC(-1, 1), "m");
    c.Real(Field(path, "y"), q.y(), CC(-1, 1), "m");
    c.Real(Field(path, "z"), q.z(), CC(-1, 1), "m");
    c.Real(Field(path, "radius"), q.radius(), OC(0, 1), "m");
  }
}

void CheckMesh(Checker& c, const std::string& p, const v1::SceneMesh& m, std::set<std::string>* walls) {
  CheckWall(c, Field(p, "wall"), m.wall(), walls);
  switch (m.source_case()) {
    case v1::SceneMesh::kStlPath:
      if (m.stl_path().empty() || m.stl_path().size() > 4096) {
        c.Fail(Field(p, "stl_path"), "must be 1..4096 characters");
      } else {
        c.AssetPath(Field(p, "stl_path"), m.stl_path());
      }
      break;
    case v1::SceneMesh::kStlText:
      if (m.stl_text().size() > kMaxStlTextBytes) {
        c.Fail(Field(p, "stl_text"), "at most " + std::to_string(kMaxStlTextBytes) + " bytes, got " +
                                         std::to_string(m.stl_text().size()));
      } else if (m.stl_text().rfind("solid", 0) != 0) {
        c.Fail(Field(p, "stl_text"), "must be ASCII STL text starting with \"solid\"");
      }
      break;
    case v1::SceneMesh::kStlAsset:
      if (!IsAssetDigest(m.stl_asset())) {
        c.Fail(Field(p, "stl_asset"), "must be \"sha256:\" and 64 lowercase hex digits (sorterctl upload FILE prints it)");
      }
      break;
    case v1::SceneMesh::SOURCE_NOT_SET: c.Fail(p, "give stl_text, stl_asset or stl_path"); break;
  }
  if (m.has_scale()) c.Real(Field(p, "scale"), m.scale(), OC(0, 1e3), "");
}

// Each particle material against each particle and each wall material (DemModel::Build
// refuses the same, this names the field and refuses before queueing).
void CheckPairs(Checker& c, const std::string& p, const v1::DemSettings& dem, const std::set<std::string>& particles,
                const std::set<std::string>& walls) {
  engine::MaterialPairTable table = engine::SeedMaterialPairTable();
  for (const v1::MaterialPair& pair : dem.pairs()) table.Set(pair.a(), pair.b(), {});
  std::set<std::string> partners = particles;
  partners.insert(walls.begin(), walls.end());
  engine::MaterialPairValues unused;
  for (const std::string& a : particles) {
    for (const std::string& b : partners) {
      if (a <= b || !particles.contains(b)) {
        if (!table.Lookup(a, b, &unused).ok()) {
          c.Fail(Field(p, "pairs"), "no pair (" + a + ", " + b + ") in Tab. 1 or dem.pairs; the scene needs one for " +
                                        "every particle material with every particle and wall material");
        }
      }
    }
  }
}

}  // namespace

void CheckScene(Checker& c, const std::string& p, const v1::SceneRun& s, const v1::Scenario& /*scenario*/) {
  CheckDemSettings(c, Field(p, "dem"), s.dem());
  if (s.has_gravity()) CheckVector(c, Field(p, "gravity"), s.gravity(), 100, "m/s^2");
  const double dt = s.dem().has_time_step() ? s.dem().time_step() : DefaultTimeStep();
  bool duration_ok = false;
  if (!s.has_duration()) {
    c.Fail(Field(p, "duration"), "required");
  } else if (c.Real(Field(p, "duration"), s.duration(), OC(0, 100), "s")) {
    duration_ok = true;
    if (std::isfinite(dt) && dt > 0 && s.duration() / dt > kMaxSceneSteps) {
      c.Fail(Field(p, "duration"), "at most " + Num(kMaxSceneSteps) + " steps of " + Num(dt) + " s, got " +
                                       Num(std::ceil(s.duration() / dt)));
      duration_ok = false;
    }
  }
  if (s.has_domain()) CheckBox(c, Field(p, "domain"), s.domain());

  std::set<std::string> particle_materials, wall_materials, shape_names;
  const std::string shp = Field(p, "shapes");
  if (s.shapes_size() == 0) {
    c.Fail(shp, "at least 1 shape is required");
  } else if (c.MaxSize(shp, s.shapes_size(), kMaxSceneShapes, "shapes")) {
    for (int i = 0; i < s.shapes_size(); ++i) {
      CheckShape(c, Index(shp, i), s.shapes(i), &particle_materials);
      if (!shape_names.insert(s.shapes(i).name()).second) {
        c.Fail(Field(Index(shp, i), "name"), "must be unique, \"" + s.shapes(i).name().substr(0, 80) + "\" repeats");
      }
    }
  }
  const std::string pp = Field(p, "particles");
  if (s.particles_size() == 0) {
    c.Fail(pp, "at least 1 particle is required");
  } else if (c.MaxSize(pp, s.particles_size(), kMaxSceneParticles, "particles")) {
    for (int i = 0; i < s.particles_size(); ++i) {
      const v1::SceneParticle& q = s.particles(i);
      const std::string path = Index(pp, i);
      if (!shape_names.contains(q.shape())) c.Fail(Field(path, "shape"), "no shape named \"" + q.shape().substr(0, 80) + "\"");
      CheckVector(c, Field(path, "position"), q.position(), 1e3, "m");
      CheckVector(c, Field(path, "velocity"), q.velocity(), 1e3, "m/s");
      CheckVector(c, Field(path, "angular_velocity"), q.angular_velocity(), 1e5, "rad/s");
      CheckOrientation(c, Field(path, "orientation"), q.orientation());
    }
  }

  const long long walls = static_cast<long long>(s.plates_size()) + 6LL * s.boxes_size() + s.meshes_size();
  if (walls > kMaxSceneWalls) {
    c.Fail(Field(p, "plates"), "at most " + std::to_string(kMaxSceneWalls) +
                                   " walls (plates + 6 per box + meshes), got " + std::to_string(walls));
  } else {
    for (int i = 0; i < s.plates_size(); ++i) {
      const v1::ScenePlate& q = s.plates(i);
      const std::string path = Index(Field(p, "plates"), i);
      CheckWall(c, Field(path, "wall"), q.wall(), &wall_materials);
      CheckVector(c, Field(path, "centre"), q.centre(), 1e3, "m");
      if (!Finite(q.u_axis()) || !(Norm(q.u_axis()) > 0)) c.Fail(Field(path, "u_axis"), "must be finite and non-zero");
      if (!Finite(q.v_axis()) || !(Norm(q.v_axis()) > 0)) c.Fail(Field(path, "v_axis"), "must be finite and non-zero");
      c.Real(Field(path, "half_u"), q.half_u(), OC(0, 100), "m");
      c.Real(Field(path, "half_v"), q.half_v(), OC(0, 100), "m");
    }
    for (int i = 0; i < s.boxes_size(); ++i) {
      const v1::SceneBox& q = s.boxes(i);
      const std::string path = Index(Field(p, "boxes"), i);
      CheckWall(c, Field(path, "wall"), q.wall(), &wall_materials);
      CheckVector(c, Field(path, "centre"), q.centre(), 1e3, "m");
      const std::string hp = Field(path, "half_extents");
      c.Real(Field(hp, "x"), q.half_extents().x(), OC(0, 100), "m");
      c.Real(Field(hp, "y"), q.half_extents().y(), OC(0, 100), "m");
      c.Real(Field(hp, "z"), q.half_extents().z(), OC(0, 100), "m");
      CheckOrientation(c, Field(path, "orientation"), q.orientation());
    }
    for (int i = 0; i < s.meshes_size(); ++i) CheckMesh(c, Index(Field(p, "meshes"), i), s.meshes(i), &wall_materials);
  }
  CheckPairs(c, Field(p, "dem"), s.dem(), particle_materials, wall_materials);

  if (duration_ok) {
    const v1::SceneOutputs& o = s.outputs();
    const std::string op = Field(p, "outputs");
    const double lo = std::isfinite(dt) && dt > 0 ? dt : DefaultTimeStep();
    if (o.has_sample_interval() &&
        c.Real(Field(op, "sample_interval"), o.sample_interval(), {lo, true, s.duration(), true, "dem.time_step"}, "s") &&
        s.duration() / o.sample_interval() > kMaxSceneRows) {
      c.Fail(Field(op, "sample_interval"), "at most " + Num(kMaxSceneRows) + " rows, got " +
                                               Num(std::ceil(s.duration() / o.sample_interval())));
    }
    if (o.has_snapshot_interval() && o.snapshot_interval() != 0.0 &&
        c.Real(Field(op, "snapshot_interval"), o.snapshot_interval(), {lo, true, s.duration(), true, "dem.time_step"}, "s") &&
        s.duration() / o.snapshot_interval() > kMaxSceneFrames) {
      c.Fail(Field(op, "snapshot_interval"), "at most " + Num(kMaxSceneFrames) + " frames, got " +
                                                 Num(std::ceil(s.duration() / o.snapshot_interval())));
    }
  }
}

}  // namespace sorter::scenario
