#include "engine/dem/scene/scene_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/dem/scene/scene_shapes.h"
#include "engine/dem/transport/clump_shapes.h"
#include "engine/geometry/sphere_wall_contact.h"
#include "engine/core/format.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;

void AddMaterial(std::vector<std::string>* materials, const std::string& code) {
  if (std::find(materials->begin(), materials->end(), code) == materials->end()) materials->push_back(code);
}

// The model and what the run needs besides it. Held by pointer: the world keeps a
// reference to the model.
struct Prepared {
  DemModel model;
  std::vector<Eigen::Quaterniond> body_to_given;  // by shape
};

EngineError Prepare(const SceneRunConfig& c, Prepared* out) {
  if (!(c.duration > 0.0) || !std::isfinite(c.duration)) return EngineError::Invalid("scene.duration: must be > 0");
  if (!(c.sample_interval > 0.0)) return EngineError::Invalid("scene.outputs.sample_interval: must be > 0");
  if (c.snapshot_interval < 0.0 || (c.snapshot_interval > 0.0 && c.snapshots == nullptr))
    return EngineError::Invalid("scene.outputs.snapshot_interval: needs a snapshot sink");
  if (c.shapes.empty()) return EngineError::Invalid("scene.shapes: at least one is required");
  if (c.particles.empty()) return EngineError::Invalid("scene.particles: at least one is required");

  DemModelConfig m;
  // Particle materials first, so that snapshot material indices of particles are small.
  for (const SceneShapeConfig& s : c.shapes) AddMaterial(&m.materials, s.material);
  for (const geometry::Plate& p : c.plates) AddMaterial(&m.materials, p.properties.material);
  for (const geometry::BoxSpec& b : c.boxes) AddMaterial(&m.materials, b.properties.material);
  for (const geometry::TriangleMesh& mesh : c.meshes) AddMaterial(&m.materials, mesh.properties.material);

  for (size_t i = 0; i < c.shapes.size(); ++i) {
    const SceneShapeConfig& s = c.shapes[i];
    if (std::string e = ValidateClumpTemplate(s.spheres); !e.empty())
      return EngineError::Invalid(Format("scene.shapes[%zu]: ", i) + e);
    if (!(s.density > 0.0) || !std::isfinite(s.density))
      return EngineError::Invalid(Format("scene.shapes[%zu].density: must be > 0", i));
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    m.shapes.push_back(ShapeFromTemplate(s.spheres, s.density, MaterialIndex(m, s.material), &q));
    out->body_to_given.push_back(q);
  }

  int next_id = 0;
  for (geometry::Plate p : c.plates) {
    p.properties.id = {next_id++};
    if (geometry::Status s = geometry::ValidatePlate(p); !s.ok())
      return EngineError::Invalid(Format("scene.plates[%d]: ", next_id - 1) + s.message);
    m.walls.plates.push_back(std::move(p));
  }
  for (size_t b = 0; b < c.boxes.size(); ++b) {
    geometry::BoxSpec spec = c.boxes[b];
    if (!(spec.half_extents.minCoeff() > 0.0) || !spec.centre.allFinite())
      return EngineError::Invalid(Format("scene.boxes[%zu]: half extents must be > 0, the centre finite", b));
    spec.orientation.normalize();
    spec.properties.id = {next_id};
    next_id += spec.open_top ? 5 : 6;
    geometry::AppendBoxPlates(spec, &m.walls.plates);
  }
  for (geometry::TriangleMesh mesh : c.meshes) {
    mesh.properties.id = {next_id++};
    m.walls.meshes.push_back(std::move(mesh));
  }
  // The contact keys of dem_world.cc hold a wall id in 10 bits.
  if (next_id > 1024) return EngineError::Invalid(Format("scene walls: %d plates and meshes, at most 1024", next_id));

  ApplyDemSettings(c.dem, c.gravity, &m);
  m.domain = c.domain;
  return DemModel::Build(std::move(m), &out->model);
}

EngineError Place(const SceneRunConfig& c, const Prepared& p, DemWorld* world) {
  const auto& shapes = p.model.config().shapes;
  const auto& meshes = p.model.config().walls.meshes;
  std::vector<geometry::WallContact> contacts;
  for (size_t i = 0; i < c.particles.size(); ++i) {
    const SceneParticleConfig& in = c.particles[i];
    if (in.shape < 0 || in.shape >= static_cast<int>(shapes.size()))
      return EngineError::Invalid(Format("scene.particles[%zu].shape: no such shape", i));
    const Eigen::Quaterniond q = (in.orientation.normalized() * p.body_to_given[in.shape]).normalized();
    // DemWorld checks particles and plates; meshes are checked here.
    const ClumpShape& s = shapes[in.shape];
    for (size_t k = 0; k < s.offsets.size(); ++k) {
      for (const geometry::TriangleMesh& mesh : meshes) {
        contacts.clear();
        if (geometry::SphereMeshContacts(in.position + q * s.offsets[k], s.radii[k], mesh, &contacts) > 0) {
          return EngineError::Invalid(Format("scene.particles[%zu]: overlaps mesh '%s' at the start", i,
                                             mesh.properties.name.c_str()));
        }
      }
    }
    if (EngineError e = world->AddClump(in.shape, in.position, in.velocity, q, q.conjugate() * in.angular_velocity);
        !e.ok()) {
      return EngineError::Invalid(Format("scene.particles[%zu]: ", i) + e.message);
    }
  }
  return EngineError::Ok();
}

SceneSample Sample(const DemWorld& world) {
  SceneSample s;
  s.time = world.state().time;
  s.kinetic_energy = world.KineticEnergy();
  s.potential_energy = world.PotentialEnergy();
  s.clump_count = static_cast<long long>(world.state().size());
  s.contact_count = static_cast<long long>(world.contact_count());
  return s;
}

ParticleSnapshot Snapshot(const DemModel& model, const DemState& st) {
  ParticleSnapshot f;
  f.time = st.time;
  for (size_t c = 0; c < st.size(); ++c) {
    const ClumpShape& s = model.config().shapes[st.shape[c]];
    const Eigen::Vector3d omega = st.orientation[c] * st.body_rate[c];
    for (size_t k = 0; k < s.offsets.size(); ++k) {
      const Eigen::Vector3d arm = st.orientation[c] * s.offsets[k];
      f.centre.push_back(st.position[c] + arm);
      f.radius.push_back(s.radii[k]);
      f.velocity.push_back(st.velocity[c] + omega.cross(arm));
      f.clump_id.push_back(st.id[c]);
      f.material.push_back(s.material);
    }
  }
  return f;
}

}  // namespace

long long SceneStepCount(double duration, double time_step) {
  // A duration that is a whole number of steps up to rounding runs exactly that many.
  return std::max(1LL, static_cast<long long>(std::ceil(duration / time_step - 1e-9)));
}

long long SceneStepsPerInterval(double interval, double time_step) {
  return std::max(1LL, std::llround(interval / time_step));
}

EngineError CheckScene(const SceneRunConfig& config) {
  auto p = std::make_unique<Prepared>();
  if (EngineError e = Prepare(config, p.get()); !e.ok()) return e;
  DemWorld world(p->model, 1);
  return Place(config, *p, &world);
}

EngineError RunScene(const SceneRunConfig& config, RunObserver& observer, SceneRunResult* out) {
  const Clock::time_point t0 = Clock::now();
  auto p = std::make_unique<Prepared>();
  if (EngineError e = Prepare(config, p.get()); !e.ok()) return e;
  const int threads = std::max(1, config.threads);
  DemWorld world(p->model, threads);
  if (EngineError e = Place(config, *p, &world); !e.ok()) return e;

  const double dt = config.dem.time_step;
  const long long steps = SceneStepCount(config.duration, dt);
  const long long sample_every = SceneStepsPerInterval(config.sample_interval, dt);
  const long long frame_every = config.snapshot_interval > 0.0 ? SceneStepsPerInterval(config.snapshot_interval, dt) : 0;
  // Progress about 200 times a run; a stop request is seen within 1000 steps.
  const long long report_every = std::max(1LL, steps / 200);
  const long long poll_every = std::min(report_every, 1000LL);

  SceneRunResult r;
  r.threads = threads;
  auto write_frame = [&]() -> EngineError {
    ++r.snapshot_frames;
    return config.snapshots->Write(Snapshot(p->model, world.state()));
  };
  r.samples.push_back(Sample(world));
  if (frame_every > 0) {
    if (EngineError e = config.snapshots->Begin(p->model.config().materials); !e.ok()) return e;
    if (EngineError e = write_frame(); !e.ok()) return e;
  }
  for (long long step = 1; step <= steps; ++step) {
    if (EngineError e = world.Step(); !e.ok()) return e;
    const bool last = step == steps;
    if (step % sample_every == 0 || last) r.samples.push_back(Sample(world));
    if (frame_every > 0 && (step % frame_every == 0 || last)) {
      if (EngineError e = write_frame(); !e.ok()) return e;
    }
    if (step % poll_every == 0 && observer.ShouldStop()) return EngineError::Cancelled();
    if (step % report_every == 0 || last) {
      RunProgress progress;
      progress.fraction = static_cast<double>(step) / static_cast<double>(steps);
      progress.step_index = step;
      progress.step_count = steps;
      progress.elapsed_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      progress.detail = Format("t = %.4g s, %zu particles, %zu contacts", world.state().time, world.state().size(),
                               world.contact_count());
      observer.OnProgress(progress);
    }
  }

  const DemState& st = world.state();
  for (size_t c = 0; c < st.size(); ++c) {
    SceneParticleState s;
    s.id = st.id[c];
    s.shape = st.shape[c];
    s.position = st.position[c];
    s.velocity = st.velocity[c];
    s.angular_velocity = st.orientation[c] * st.body_rate[c];
    s.orientation = (st.orientation[c] * p->body_to_given[s.shape].conjugate()).normalized();
    r.particles.push_back(s);
  }
  // By id: the world may have reordered its clumps in space (DemWorld::SortClumpsSpatially).
  std::sort(r.particles.begin(), r.particles.end(),
            [](const SceneParticleState& a, const SceneParticleState& b) { return a.id < b.id; });
  r.removed = world.removed();
  r.steps = steps;
  r.simulated_time = st.time;
  r.wall_time_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
