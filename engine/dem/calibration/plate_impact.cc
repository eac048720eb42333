#include "engine/dem/calibration/plate_impact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/dem/calibration/sample_spread.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;

EngineError RunOnce(const PlateImpactConfig& c, uint64_t seed, RunObserver& observer, PlateImpactRun* run) {
  const auto start = Clock::now();
  run->seed = seed;
  DemModelConfig mc = BaseModelConfig(c.dem, c.gravity);
  mc.materials = {c.particles.pair_code};
  if (c.plate_material != c.particles.pair_code) mc.materials.push_back(c.plate_material);
  const ParticleShapes particles = AppendParticleShapes(c.particles, 0, &mc.shapes);
  const double br = particles.bounding_radius;

  const double a = c.plate_angle_deg * std::numbers::pi / 180.0;
  geometry::WallProperties props;
  props.id = geometry::WallId{0};
  props.name = "impact_plate";
  props.material = c.plate_material;
  // u down the slope toward +x, v = +y: u x v = (sin a, 0, cos a), up and toward +x.
  mc.walls.plates.push_back(geometry::MakePlate(Eigen::Vector3d::Zero(), Eigen::Vector3d(std::cos(a), 0.0, -std::sin(a)),
                                                Eigen::Vector3d::UnitY(), 0.5 * c.plate_length, 0.5 * c.plate_width,
                                                geometry::PlateSides::kOneSided, props));
  const long long count = std::max(1LL, std::llround(c.drop_mass / particles.mean_mass));
  // The block: as many lattice layers over the footprint as the count needs.
  const double spacing = 2.1 * br;
  const long long per_side = std::max(1LL, static_cast<long long>(std::floor((c.block_width - 2.1 * br) / spacing)) + 1);
  const long long layers = (count + per_side * per_side - 1) / (per_side * per_side);
  // The block's bottom over the plate's centre clears the plate's highest point under it.
  const double bottom = c.drop_height + 0.5 * c.block_width * std::tan(a);
  geometry::Aabb region;
  region.min = Eigen::Vector3d(-0.5 * c.block_width, -0.5 * c.block_width, bottom);
  region.max = Eigen::Vector3d(0.5 * c.block_width, 0.5 * c.block_width,
                               bottom + 2.1 * br + static_cast<double>(layers) * spacing);
  const double span = std::max({std::abs(c.box_edges[0]), std::abs(c.box_edges[3]), c.plate_length, c.block_width});
  mc.domain.min = Eigen::Vector3d(-2.0 * span, -2.0 * span, c.box_rim_z - 0.1);
  mc.domain.max = Eigen::Vector3d(2.0 * span, 2.0 * span, region.max.z() + 0.1);

  DemModel model;
  if (EngineError e = DemModel::Build(std::move(mc), &model); !e.ok()) return e;
  DemWorld world(model, c.threads);
  long long placed = 0;
  if (EngineError e = FillLattice(particles, region, [](const Eigen::Vector3d&) { return true; }, count, seed, &world,
                                  &placed);
      !e.ok())
    return e;
  run->clumps = placed;
  double dropped = 0.0;
  for (size_t i = 0; i < world.state().size(); ++i) dropped += model.config().shapes[world.state().shape[i]].mass;

  std::array<double, 3> box_mass{};
  double missed = 0.0;
  std::vector<uint32_t> caught;
  long long n = 0;
  while (world.state().size() > 0 && world.state().time < c.max_time) {
    if (EngineError e = world.Step(); !e.ok()) return e;
    caught.clear();
    const DemState& s = world.state();
    for (size_t i = 0; i < s.size(); ++i) {
      if (s.position[i].z() >= c.box_rim_z) continue;
      const double m = model.config().shapes[s.shape[i]].mass;
      const double x = s.position[i].x();
      int box = -1;
      for (int k = 0; k < 3; ++k) {
        if (x >= c.box_edges[k] && x < c.box_edges[k + 1]) box = k;
      }
      if (box < 0) {
        missed += m;
      } else {
        box_mass[box] += m;
      }
      caught.push_back(s.id[i]);
    }
    if (!caught.empty()) world.RemoveClumps(caught);
    if ((++n & 1023) == 0 && observer.ShouldStop()) return EngineError::Cancelled();
  }
  // Clumps that left the domain sideways before reaching the rim count as missed: they are
  // neither in a box nor remaining, so the balance below takes them.
  double remaining = 0.0;
  for (size_t i = 0; i < world.state().size(); ++i) remaining += model.config().shapes[world.state().shape[i]].mass;
  for (int k = 0; k < 3; ++k) run->fractions[k] = box_mass[k] / dropped;
  run->remaining_fraction = remaining / dropped;
  run->missed_fraction =
      std::max(0.0, 1.0 - run->fractions[0] - run->fractions[1] - run->fractions[2] - run->remaining_fraction);
  run->end_time = world.state().time;
  run->sphere_steps = world.profile().sphere_steps;
  run->wall_time_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return EngineError::Ok();
}

}  // namespace

EngineError ValidatePlateImpact(const PlateImpactConfig& c) {
  if (EngineError e = ValidateParticles(c.particles, "plate_impact.particles"); !e.ok()) return e;
  if (!(c.plate_angle_deg > 0.0 && c.plate_angle_deg < 90.0))
    return EngineError::Invalid("plate_impact.plate_angle_deg: must be in (0, 90)");
  if (!(c.plate_length > 0.0 && c.plate_width > 0.0))
    return EngineError::Invalid("plate_impact.plate_length, plate_width: must be > 0");
  if (!(c.drop_mass > 0.0 && c.drop_mass <= 10.0))
    return EngineError::Invalid("plate_impact.drop_mass: must be in (0, 10] kg");
  if (!(c.drop_height > 0.0)) return EngineError::Invalid("plate_impact.drop_height: must be > 0");
  if (!(c.block_width > 0.0 && c.block_width < c.plate_width))
    return EngineError::Invalid("plate_impact.block_width: must be in (0, plate_width)");
  for (int k = 0; k < 3; ++k) {
    if (!(c.box_edges[k] < c.box_edges[k + 1]))
      return EngineError::Invalid("plate_impact.box_edges: must increase (each box an empty x range otherwise)");
  }
  const double lower_edge_z = -0.5 * c.plate_length * std::sin(c.plate_angle_deg * std::numbers::pi / 180.0);
  if (!(c.box_rim_z < lower_edge_z))
    return EngineError::Invalid("plate_impact.box_rim_z: must be below the plate's lower edge");
  if (!(c.max_time > 0.0)) return EngineError::Invalid("plate_impact.max_time: must be > 0");
  if (!(c.gravity > 0.0)) return EngineError::Invalid("plate_impact.gravity: must be > 0");
  if (c.seeds.empty()) return EngineError::Invalid("plate_impact.seeds: at least one is required");
  if (c.threads < 1) return EngineError::Invalid("plate_impact.threads: must be >= 1");
  return EngineError::Ok();
}

EngineError RunPlateImpact(const PlateImpactConfig& c, RunObserver& observer, PlateImpactResult* out) {
  *out = PlateImpactResult{};
  if (EngineError e = ValidatePlateImpact(c); !e.ok()) return e;
  std::array<std::vector<double>, 3> fractions;
  for (uint64_t seed : c.seeds) {
    PlateImpactRun run;
    if (EngineError e = RunOnce(c, seed, observer, &run); !e.ok()) return e;
    for (int k = 0; k < 3; ++k) fractions[k].push_back(run.fractions[k]);
    out->runs.push_back(run);
  }
  for (int k = 0; k < 3; ++k) {
    const SampleSpread s = Spread(fractions[k]);
    out->mean_fractions[k] = s.mean;
    out->std_fractions[k] = s.std;
  }
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
