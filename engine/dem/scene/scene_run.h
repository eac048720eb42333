// The scene run: a generic DEM experiment with explicit particles and walls (drop tests,
// incline slides, box pours, users' own set-ups), run by the same DemModel and DemWorld
// as the sorter's scenes. Plain config in, plain result out; the worker maps the API.
//
// Order of a run: build the model (refuses a step too large for the contact time naming
// the safe step, a missing material pair naming it), add every particle (refuses one that
// overlaps another particle or a wall, or lies outside the domain, naming its index),
// then step to the duration, sampling the time series and snapshot frames every whole
// number of steps nearest the requested interval (t = 0 and the end always included).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/clump/clump_template.h"
#include "engine/dem/transport/dem_settings.h"
#include "engine/dem/transport/particle_snapshot.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/box.h"
#include "engine/geometry/plate.h"
#include "engine/geometry/triangle_mesh.h"

namespace sorter::engine::dem {

struct SceneShapeConfig {
  std::string material;   // material code
  double density = 0.0;   // kg/m^3, > 0
  ClumpTemplate spheres;  // name and spheres in the shape's own frame (need not be centred)
};

struct SceneParticleConfig {
  int shape = 0;  // index into SceneRunConfig::shapes
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m, centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, world frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // shape frame -> world
};

struct SceneRunConfig {
  DemSettings dem;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s^2
  double duration = 0.0;                     // s, > 0
  geometry::Aabb domain;                     // empty = particles are never removed
  std::vector<SceneShapeConfig> shapes;
  std::vector<SceneParticleConfig> particles;
  // Walls. Ids are assigned here in this order (plates, then each box's plates, then
  // meshes), so callers leave WallProperties::id unset.
  std::vector<geometry::Plate> plates;
  std::vector<geometry::BoxSpec> boxes;
  std::vector<geometry::TriangleMesh> meshes;
  double sample_interval = 0.0;    // s, > 0
  double snapshot_interval = 0.0;  // s, 0 = no frames
  SnapshotSink* snapshots = nullptr;  // not owned; required when snapshot_interval > 0
  int threads = 1;
};

struct SceneSample {
  double time = 0.0;              // s
  double kinetic_energy = 0.0;    // J
  double potential_energy = 0.0;  // J
  long long clump_count = 0;
  long long contact_count = 0;
};

struct SceneParticleState {
  uint32_t id = 0;  // = index into SceneRunConfig::particles
  int shape = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // rad/s, world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // shape frame -> world
};

struct SceneRunResult {
  std::vector<SceneSample> samples;
  std::vector<SceneParticleState> particles;  // at the end, those not removed
  std::vector<RemovedClump> removed;
  long long steps = 0;
  double simulated_time = 0.0;   // s
  long long snapshot_frames = 0;
  double wall_time_seconds = 0.0;
  int threads = 1;
};

// Steps of a run and between samples, as RunScene uses them.
long long SceneStepCount(double duration, double time_step);
long long SceneStepsPerInterval(double interval, double time_step);

// Builds the model and the world with every particle placed, without stepping: what
// RunScene does first, for callers that want to refuse a bad scene before queueing it.
EngineError CheckScene(const SceneRunConfig& config);

EngineError RunScene(const SceneRunConfig& config, RunObserver& observer, SceneRunResult* out);

}  // namespace sorter::engine::dem
