#include "engine/dem/calibration/static_repose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/dem/calibration/lifted_cylinder.h"
#include "engine/dem/calibration/sample_spread.h"
#include "engine/dem/calibration/surface_fit.h"
#include "engine/core/format.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kColumnDensityFactor = 1e6;  // columns are this much denser than particles

void AddMissingPair(const std::string& a, const std::string& b, const std::string& copy_a, const std::string& copy_b,
                    MaterialPairTable* table) {
  MaterialPairValues v;
  if (table->Lookup(a, b, &v).ok()) return;
  if (table->Lookup(copy_a, copy_b, &v).ok()) table->Set(a, b, v);
}

int AddMaterial(const std::string& code, std::vector<std::string>* materials) {
  const auto it = std::find(materials->begin(), materials->end(), code);
  if (it != materials->end()) return static_cast<int>(it - materials->begin());
  materials->push_back(code);
  return static_cast<int>(materials->size()) - 1;
}

EngineError RunOnce(const StaticReposeConfig& c, uint64_t seed, RunObserver& observer, StaticReposeRun* run) {
  const auto start = Clock::now();
  run->seed = seed;
  DemModelConfig mc = BaseModelConfig(c.dem, c.gravity);
  const int particle_material = AddMaterial(c.particles.pair_code, &mc.materials);
  AddMaterial(c.floor_material, &mc.materials);
  const int cylinder_material = AddMaterial(c.cylinder_material, &mc.materials);
  AddMissingPair(c.cylinder_material, c.cylinder_material, c.particles.pair_code, c.cylinder_material, &mc.pairs);
  AddMissingPair(c.cylinder_material, c.floor_material, c.particles.pair_code, c.floor_material, &mc.pairs);
  const ParticleShapes particles = AppendParticleShapes(c.particles, particle_material, &mc.shapes);
  const double br = particles.bounding_radius;

  // How tall the fill lattice is: points per layer in the disc, layers for the count.
  const long long count = std::max(1LL, std::llround(c.fill_mass / particles.mean_mass));
  const double spacing = 2.1 * br;
  const double inner = c.cylinder_radius - 1.05 * br;  // the lattice jitter stays clear of the columns
  long long per_layer = 0;
  for (double x = -c.cylinder_radius + br; x <= c.cylinder_radius - br; x += spacing) {
    for (double y = -c.cylinder_radius + br; y <= c.cylinder_radius - br; y += spacing) {
      if (std::hypot(x, y) <= inner) ++per_layer;
    }
  }
  if (per_layer == 0) return EngineError::Invalid("static_repose.cylinder_radius: no particle fits inside");
  const long long layers = (count + per_layer - 1) / per_layer;
  const double fill_top = 2.1 * br + static_cast<double>(layers) * spacing;

  CylinderOfSpheres cyl;
  cyl.inner_radius = c.cylinder_radius;
  cyl.height = fill_top + 2.0 * br;
  cyl.sphere_radius = c.cylinder_sphere_radius;
  const CylinderLayout layout = LayOutCylinder(cyl);
  if (layout.column_gap >= br)
    return EngineError::Invalid(Format(
        "static_repose.cylinder_sphere_radius: the gap between columns (%.3g m) would let particles of bounding "
        "radius %.3g m through; use a smaller cylinder radius or larger spheres",
        layout.column_gap, br));
  const double particle_density = particles.mean_mass / (4.0 / 3.0 * std::numbers::pi * br * br * br);
  const int column_shape = static_cast<int>(mc.shapes.size());
  mc.shapes.push_back(ColumnShape(layout.spheres_per_column, c.cylinder_sphere_radius,
                                  kColumnDensityFactor * particle_density, cylinder_material));

  geometry::WallProperties floor_props;
  floor_props.id = geometry::WallId{0};
  floor_props.name = "floor";
  floor_props.material = c.floor_material;
  mc.walls.plates.push_back(geometry::MakePlate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                                Eigen::Vector3d::UnitY(), c.floor_half_size, c.floor_half_size,
                                                geometry::PlateSides::kOneSided, floor_props));
  // Room above for the lifted cylinder: it rises by at most its own height plus r_w.
  const double top = 3.0 * cyl.height + 0.1;
  mc.domain.min = Eigen::Vector3d(-c.floor_half_size, -c.floor_half_size, -0.05);
  mc.domain.max = Eigen::Vector3d(c.floor_half_size, c.floor_half_size, top);

  DemModel model;
  if (EngineError e = DemModel::Build(std::move(mc), &model); !e.ok()) return e;
  DemWorld world(model, c.threads);
  uint32_t first_id = 0;
  for (size_t k = 0; k < layout.centres.size(); ++k) {
    uint32_t id = 0;
    if (EngineError e = world.AddClump(column_shape, layout.centres[k], Eigen::Vector3d::Zero(),
                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), &id);
        !e.ok())
      return e;
    if (k == 0) first_id = id;
  }
  CylinderLift lift(first_id, layout.centres, c.settle_time, c.lift_speed);
  world.AddForcing(&lift);
  geometry::Aabb region;
  region.min = Eigen::Vector3d(-c.cylinder_radius, -c.cylinder_radius, 0.0);
  region.max = Eigen::Vector3d(c.cylinder_radius, c.cylinder_radius, fill_top + br);
  long long placed = 0;
  auto inside = [&](const Eigen::Vector3d& p) { return std::hypot(p.x(), p.y()) <= inner; };
  if (EngineError e = FillLattice(particles, region, inside, count, seed, &world, &placed); !e.ok()) return e;
  run->clumps = placed;

  auto is_particle = [&](size_t i) { return world.state().shape[i] != column_shape; };
  if (EngineError e = StepUntil(c.settle_time, &world, observer); !e.ok()) return e;
  // Lift until the lower rim (0.1 r_w above the floor at rest) clears the highest particle.
  double highest = 0.0;
  for (size_t i = 0; i < world.state().size(); ++i) {
    if (is_particle(i)) highest = std::max(highest, world.state().position[i].z() + br);
  }
  const double lift_end = c.settle_time + (highest + c.cylinder_sphere_radius) / c.lift_speed;
  if (EngineError e = StepUntil(lift_end, &world, observer); !e.ok()) return e;
  std::vector<uint32_t> columns(layout.centres.size());
  for (size_t k = 0; k < columns.size(); ++k) columns[k] = first_id + static_cast<uint32_t>(k);
  world.RemoveClumps(columns);
  run->lift_end_time = world.state().time;
  if (EngineError e = StepUntil(run->lift_end_time + c.rest_time, &world, observer); !e.ok()) return e;

  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  SphereCentres(model, world.state(), is_particle, &centres, &radii);
  const PileFit fit = FitPile(centres, radii, Eigen::Vector2d::Zero(), 0.0, c.profile_bin_diameters * 2.0 * br,
                              c.foot_height_diameters * 2.0 * br, c.fit_inner_fraction);
  run->angle_deg = fit.angle_deg;
  run->foot_radius = fit.foot_radius;
  run->fit_points = fit.line.points;
  run->profile = fit.profile;
  run->lost = static_cast<long long>(world.removed().size());
  run->simulated_time = world.state().time;
  run->sphere_steps = world.profile().sphere_steps;
  run->wall_time_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return EngineError::Ok();
}

}  // namespace

EngineError ValidateStaticRepose(const StaticReposeConfig& c) {
  if (EngineError e = ValidateParticles(c.particles, "static_repose.particles"); !e.ok()) return e;
  if (!(c.cylinder_radius > 0.0 && c.cylinder_radius <= 1.0))
    return EngineError::Invalid("static_repose.cylinder_radius: must be in (0, 1] m");
  if (!(c.cylinder_sphere_radius >= 0.2e-3 && c.cylinder_sphere_radius <= 0.5 * c.cylinder_radius))
    return EngineError::Invalid("static_repose.cylinder_sphere_radius: must be in [0.0002 m, cylinder_radius / 2]");
  if (!(c.fill_mass > 0.0 && c.fill_mass <= 100.0))
    return EngineError::Invalid("static_repose.fill_mass: must be in (0, 100] kg");
  if (!(c.settle_time >= 0.0)) return EngineError::Invalid("static_repose.settle_time: must be >= 0");
  if (!(c.lift_speed > 0.0 && c.lift_speed <= 1.0))
    return EngineError::Invalid("static_repose.lift_speed: must be in (0, 1] m/s");
  if (!(c.rest_time > 0.0)) return EngineError::Invalid("static_repose.rest_time: must be > 0");
  if (!(c.floor_half_size > 2.0 * c.cylinder_radius))
    return EngineError::Invalid("static_repose.floor_half_size: must exceed 2 cylinder radii");
  if (!(c.profile_bin_diameters > 0.0 && c.profile_bin_diameters <= 4.0))
    return EngineError::Invalid("static_repose.profile_bin_diameters: must be in (0, 4]");
  if (!(c.foot_height_diameters > 0.0))
    return EngineError::Invalid("static_repose.foot_height_diameters: must be > 0");
  if (!(c.fit_inner_fraction >= 0.0 && c.fit_inner_fraction < 1.0))
    return EngineError::Invalid("static_repose.fit_inner_fraction: must be in [0, 1)");
  if (!(c.gravity > 0.0)) return EngineError::Invalid("static_repose.gravity: must be > 0");
  if (c.seeds.empty()) return EngineError::Invalid("static_repose.seeds: at least one is required");
  if (c.threads < 1) return EngineError::Invalid("static_repose.threads: must be >= 1");
  return EngineError::Ok();
}

EngineError RunStaticRepose(const StaticReposeConfig& c, RunObserver& observer, StaticReposeResult* out) {
  *out = StaticReposeResult{};
  if (EngineError e = ValidateStaticRepose(c); !e.ok()) return e;
  std::vector<double> angles;
  for (uint64_t seed : c.seeds) {
    StaticReposeRun run;
    if (EngineError e = RunOnce(c, seed, observer, &run); !e.ok()) return e;
    angles.push_back(run.angle_deg);
    out->runs.push_back(run);
  }
  const SampleSpread s = Spread(angles);
  out->mean_angle_deg = s.mean;
  out->std_angle_deg = s.std;
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
