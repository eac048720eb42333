#include "scenario/scene_convert.h"

#include <cmath>
#include <map>
#include <numbers>

#include "engine/dem/scene/scene_shapes.h"
#include "engine/geometry/stl_reader.h"
#include "scenario/dem_settings_convert.h"

namespace sorter::scenario {
namespace {

namespace dem = engine::dem;
namespace geo = engine::geometry;

constexpr double kDefaultSamplesPerRun = 100.0;

std::string At(const std::string& path, int i) { return path + "[" + std::to_string(i) + "]"; }

Eigen::Vector3d ToVector(const v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }

v1::Vector3 FromVector(const Eigen::Vector3d& v) {
  v1::Vector3 out;
  out.set_x(v.x());
  out.set_y(v.y());
  out.set_z(v.z());
  return out;
}

bool ToOrientation(const v1::Orientation& in, const std::string& path, Eigen::Quaterniond* out, std::string* error) {
  switch (in.rotation_case()) {
    case v1::Orientation::kQuaternion: {
      const v1::Quaternion& q = in.quaternion();
      const Eigen::Quaterniond r(q.w(), q.x(), q.y(), q.z());
      if (!(r.norm() > 1e-12) || !r.coeffs().allFinite()) {
        *error = path + ".quaternion: must be finite and not all zero";
        return false;
      }
      *out = r.normalized();
      return true;
    }
    case v1::Orientation::kAxisAngle: {
      const Eigen::Vector3d axis = ToVector(in.axis_angle().axis());
      if (!(axis.norm() > 1e-12) || !axis.allFinite()) {
        *error = path + ".axis_angle.axis: must be finite and non-zero";
        return false;
      }
      *out = Eigen::Quaterniond(Eigen::AngleAxisd(in.axis_angle().angle_deg() * std::numbers::pi / 180.0, axis.normalized()));
      return true;
    }
    case v1::Orientation::ROTATION_NOT_SET: break;
  }
  *out = Eigen::Quaterniond::Identity();
  return true;
}

geo::WallProperties ToWall(const v1::SceneWall& w, const std::string& fallback_name) {
  geo::WallProperties p;
  p.name = w.name().empty() ? fallback_name : w.name();
  p.material = w.material();
  p.surface_velocity = ToVector(w.surface_velocity());
  return p;
}

bool ToShape(const v1::SceneShape& in, const std::string& path, dem::SceneShapeConfig* out, std::string* error) {
  const bool has_spheres = in.spheres_size() > 0, has_template = !in.library_template().empty();
  if (has_spheres == has_template) {
    *error = path + ": give exactly one of spheres and library_template";
    return false;
  }
  out->material = in.material();
  double density = in.has_density() ? in.density() : 0.0;
  if (has_template) {
    double library_density = 0.0;
    if (std::string e = dem::ResolveLibraryTemplate(in.library_template(), &out->spheres, &library_density);
        !e.empty()) {
      *error = path + ".library_template: " + e;
      return false;
    }
    if (!in.has_density()) density = library_density;
  } else {
    if (!in.has_density()) {
      *error = path + ".density: required for a shape given by spheres";
      return false;
    }
    for (const v1::SceneSphere& s : in.spheres()) {
      out->spheres.offsets.emplace_back(s.x(), s.y(), s.z());
      out->spheres.radii.push_back(s.radius());
    }
  }
  out->spheres.name = in.name();
  out->spheres.material = in.material();
  if (std::string e = engine::ValidateClumpTemplate(out->spheres); !e.empty()) {
    *error = path + ": " + e;
    return false;
  }
  if (!(density > 0.0) || !std::isfinite(density)) {
    *error = path + ".density: must be > 0";
    return false;
  }
  out->density = density;
  return true;
}

bool ToMesh(const v1::SceneMesh& in, const std::string& path, const AssetPolicy& assets, geo::TriangleMesh* out,
            std::string* error) {
  geo::StlReadOptions options = geo::DefaultStlReadOptions();
  if (in.has_scale()) options.scale = in.scale();
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    *error = path + ".scale: must be > 0";
    return false;
  }
  // Containers and obstacles must be closed to hold particles; an open ramp is asked for.
  options.mesh.require_closed = !in.allow_open();
  const geo::WallProperties wall = ToWall(in.wall(), path);
  geo::Status s;
  std::string field;
  switch (in.source_case()) {
    case v1::SceneMesh::kStlPath: {
      field = ".stl_path";
      std::string file;
      if (!ResolveAssetPath(assets, path + field, in.stl_path(), &file, error)) return false;
      if (!assets.load) return true;  // checked, not read (the server's cost estimate)
      s = geo::ReadStlFile(file, options, wall, out);
      break;
    }
    case v1::SceneMesh::kStlAsset: {
      field = ".stl_asset";
      std::string file;
      if (!ResolveAssetDigest(assets, path + field, in.stl_asset(), &file, error)) return false;
      if (!assets.load) return true;
      s = geo::ReadStlFile(file, options, wall, out);
      break;
    }
    case v1::SceneMesh::kStlText:
      field = ".stl_text";
      s = geo::ParseStl(in.stl_text(), path + field, options, wall, out);
      break;
    case v1::SceneMesh::SOURCE_NOT_SET:
      *error = path + ": give stl_text, stl_asset or stl_path";
      return false;
  }
  if (!s.ok()) {
    *error = path + field + ": " + s.message +
             (in.allow_open() ? "" : " (set allow_open for an open surface such as a ramp)");
    return false;
  }
  return true;
}

}  // namespace

bool ToSceneRunConfig(const v1::Scenario& scenario, dem::SceneRunConfig* out, std::string* error,
                      const AssetPolicy& assets) {
  if (scenario.run_case() != v1::Scenario::kScene) {
    *error = "scenario.run: not a scene run";
    return false;
  }
  const v1::SceneRun& in = scenario.scene();
  const std::string p = "scenario.scene";
  dem::SceneRunConfig c;
  if (!ToDemSettings(in.dem(), &c.dem, error)) {
    *error = p + "." + *error;
    return false;
  }
  const double g = scenario.has_gravity() ? scenario.gravity() : -dem::SceneRunConfig{}.gravity.z();
  c.gravity = in.has_gravity() ? ToVector(in.gravity()) : Eigen::Vector3d(0.0, 0.0, -g);
  if (!in.has_duration()) {
    *error = p + ".duration: required";
    return false;
  }
  c.duration = in.duration();
  if (in.has_domain()) {
    c.domain.min = ToVector(in.domain().min());
    c.domain.max = ToVector(in.domain().max());
  }

  std::map<std::string, int> shape_index;
  for (int i = 0; i < in.shapes_size(); ++i) {
    const std::string path = At(p + ".shapes", i);
    if (!shape_index.emplace(in.shapes(i).name(), i).second) {
      *error = path + ".name: \"" + in.shapes(i).name() + "\" is used by an earlier shape";
      return false;
    }
    dem::SceneShapeConfig shape;
    if (!ToShape(in.shapes(i), path, &shape, error)) return false;
    c.shapes.push_back(std::move(shape));
  }
  for (int i = 0; i < in.particles_size(); ++i) {
    const v1::SceneParticle& q = in.particles(i);
    const std::string path = At(p + ".particles", i);
    const auto it = shape_index.find(q.shape());
    if (it == shape_index.end()) {
      *error = path + ".shape: no shape named \"" + q.shape() + "\"";
      return false;
    }
    dem::SceneParticleConfig particle;
    particle.shape = it->second;
    particle.position = ToVector(q.position());
    particle.velocity = ToVector(q.velocity());
    particle.angular_velocity = ToVector(q.angular_velocity());
    if (!ToOrientation(q.orientation(), path + ".orientation", &particle.orientation, error)) return false;
    c.particles.push_back(particle);
  }
  for (int i = 0; i < in.plates_size(); ++i) {
    const v1::ScenePlate& q = in.plates(i);
    const std::string path = At(p + ".plates", i);
    const Eigen::Vector3d u = ToVector(q.u_axis()), v = ToVector(q.v_axis());
    // Gram-Schmidt in MakePlate needs two independent directions.
    if (!(u.norm() > 0.0) || !(v.norm() > 0.0) || !(u.normalized().cross(v.normalized()).norm() > 1e-6)) {
      *error = path + ": u_axis and v_axis must be non-zero and not parallel";
      return false;
    }
    c.plates.push_back(geo::MakePlate(ToVector(q.centre()), u, v, q.half_u(), q.half_v(),
                                      q.two_sided() ? geo::PlateSides::kTwoSided : geo::PlateSides::kOneSided,
                                      ToWall(q.wall(), path)));
  }
  for (int i = 0; i < in.boxes_size(); ++i) {
    const v1::SceneBox& q = in.boxes(i);
    const std::string path = At(p + ".boxes", i);
    geo::BoxSpec box;
    box.centre = ToVector(q.centre());
    box.half_extents = ToVector(q.half_extents());
    if (!(box.half_extents.minCoeff() > 0.0)) {
      *error = path + ".half_extents: each must be > 0";
      return false;
    }
    if (!ToOrientation(q.orientation(), path + ".orientation", &box.orientation, error)) return false;
    box.open_top = q.open_top();
    box.free_side = q.keep_outside() ? geo::BoxFreeSide::kOutside : geo::BoxFreeSide::kInside;
    box.properties = ToWall(q.wall(), path);
    c.boxes.push_back(box);
  }
  for (int i = 0; i < in.meshes_size(); ++i) {
    geo::TriangleMesh mesh;
    if (!ToMesh(in.meshes(i), At(p + ".meshes", i), assets, &mesh, error)) return false;
    c.meshes.push_back(std::move(mesh));
  }
  const v1::SceneOutputs& o = in.outputs();
  c.sample_interval = o.has_sample_interval() ? o.sample_interval() : c.duration / kDefaultSamplesPerRun;
  c.snapshot_interval = o.has_snapshot_interval() ? o.snapshot_interval() : 0.0;
  c.threads = static_cast<int>(scenario.has_threads() ? scenario.threads() : 0);
  *out = std::move(c);
  return true;
}

v1::Scenario FromSceneRunConfig(const dem::SceneRunConfig& c, const v1::Scenario& submitted) {
  v1::Scenario out = submitted;
  v1::SceneRun* s = out.mutable_scene();
  *s->mutable_dem() = FromDemSettings(c.dem);
  *s->mutable_gravity() = FromVector(c.gravity);
  s->set_duration(c.duration);
  for (int i = 0; i < s->shapes_size() && i < static_cast<int>(c.shapes.size()); ++i) {
    s->mutable_shapes(i)->set_density(c.shapes[i].density);
  }
  for (int i = 0; i < s->meshes_size(); ++i) {
    if (!s->meshes(i).has_scale()) s->mutable_meshes(i)->set_scale(1.0);
  }
  s->mutable_outputs()->set_sample_interval(c.sample_interval);
  s->mutable_outputs()->set_snapshot_interval(c.snapshot_interval);
  return out;
}

}  // namespace sorter::scenario
