#include "engine/dem/calibration/rotating_drum.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/dem/calibration/drum_walls.h"
#include "engine/dem/calibration/sample_spread.h"
#include "engine/dem/calibration/surface_fit.h"
#include "engine/core/format.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kFillBatches = 8;
constexpr double kBatchSettle = 0.15;  // s, a lattice layer falls ~2 cm and comes to rest

// The drum's axis is at x = z = 0.
double BedCentroidAngleDeg(const DemModel& model, const DemState& state) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (size_t i = 0; i < state.size(); ++i) {
    const double m = model.config().shapes[state.shape[i]].mass;
    moment += m * state.position[i];
    mass += m;
  }
  const Eigen::Vector3d c = moment / mass;
  return std::atan2(std::abs(c.x()), std::abs(c.z())) * 180.0 / std::numbers::pi;
}

EngineError RunPoint(const RotatingDrumConfig& c, double rpm, uint64_t seed, RunObserver& observer,
                     RotatingDrumPoint* point) {
  const auto start = Clock::now();
  point->speed_rpm = rpm;
  point->seed = seed;
  DemModelConfig mc = BaseModelConfig(c.dem, c.gravity);
  mc.materials = {c.particles.pair_code};
  if (c.wall_material != c.particles.pair_code) mc.materials.push_back(c.wall_material);
  mc.materials.push_back(kDrumEndMaterial);
  MaterialPairValues wall;
  if (EngineError e = mc.pairs.Lookup(c.particles.pair_code, c.wall_material, &wall); !e.ok())
    return EngineError::Invalid("rotating_drum.wall_material: " + e.message);
  mc.pairs.Set(c.particles.pair_code, kDrumEndMaterial, {wall.restitution, c.end_cap_sliding_friction, 0.0});
  const ParticleShapes particles = AppendParticleShapes(c.particles, 0, &mc.shapes);
  const double br = particles.bounding_radius;

  DrumWallsConfig dw;
  dw.radius = c.radius;
  dw.depth = c.depth;
  dw.segments = c.wall_segments;
  dw.omega = rpm * 2.0 * std::numbers::pi / 60.0;
  dw.wall_material = c.wall_material;
  mc.walls = BuildDrumWalls(dw);
  mc.domain.min = Eigen::Vector3d(-1.2 * c.radius, -0.1 * c.depth, -1.2 * c.radius);
  mc.domain.max = Eigen::Vector3d(1.2 * c.radius, 1.1 * c.depth, 1.2 * c.radius);

  DemModel model;
  if (EngineError e = DemModel::Build(std::move(mc), &model); !e.ok()) return e;
  DemWorld world(model, c.threads);
  const double volume = std::numbers::pi * c.radius * c.radius * c.depth;
  // Solid volume from the mean mass and the material density.
  const double density = c.particles.library.templates.empty() ? c.particles.sphere_density : c.particles.library.density;
  const long long count =
      std::max(1LL, std::llround(c.fill_fraction * c.packing_fraction * volume * density / particles.mean_mass));
  // The plates are tangent to the circle of radius R, so the circle lies inside the polygon.
  const double inner = c.radius - 1.05 * br;
  geometry::Aabb region;
  region.min = Eigen::Vector3d(-c.radius, 0.0, -c.radius);
  region.max = Eigen::Vector3d(c.radius, c.depth, c.radius);
  long long placed = 0;
  auto inside = [&](const Eigen::Vector3d& p) { return std::hypot(p.x(), p.z()) <= inner; };
  // In batches: the loose lattice holds less than a settled bed, so each batch settles for
  // kBatchSettle before the next fills the lattice points left free above it.
  for (int batch = 0; batch < kFillBatches && placed < count; ++batch) {
    long long added = 0;
    if (EngineError e = FillLattice(particles, region, inside, count - placed, seed + batch, &world, &added); !e.ok())
      return e;
    placed += added;
    if (placed < count) {
      if (EngineError e = StepUntil(world.state().time + kBatchSettle, &world, observer); !e.ok()) return e;
    }
  }
  const double filled = world.state().time;
  if (placed < count)
    return EngineError::Invalid(Format(
        "rotating_drum.fill_fraction: %lld clumps needed, only %lld fit on the fill lattice; lower fill_fraction",
        count, placed));
  point->clumps = placed;

  const double spin_up = filled + c.settle_time + c.spin_up_revolutions * 60.0 / rpm;
  if (EngineError e = StepUntil(spin_up, &world, observer); !e.ok()) return e;
  std::vector<double> angles, centroid_angles;
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  const int samples = std::max(1, static_cast<int>(std::floor(c.measure_time / c.sample_interval + 1e-9)));
  for (int k = 1; k <= samples; ++k) {
    if (EngineError e = StepUntil(spin_up + k * c.sample_interval, &world, observer); !e.ok()) return e;
    SphereCentres(model, world.state(), [](size_t) { return true; }, &centres, &radii);
    const LineFit fit = FitDrumSurface(centres, radii, 0.0, c.profile_half_width * c.radius, 2.0 * br);
    if (fit.ok) angles.push_back(SlopeAngleDeg(fit.slope));
    centroid_angles.push_back(BedCentroidAngleDeg(model, world.state()));
  }
  const SampleSpread s = Spread(angles);
  point->angle_deg = s.mean;
  point->angle_std_deg = s.std;
  point->samples = static_cast<int>(angles.size());
  point->centroid_angle_deg = Spread(centroid_angles).mean;
  point->lost = static_cast<long long>(world.removed().size());
  point->sphere_steps = world.profile().sphere_steps;
  point->wall_time_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (angles.empty()) return EngineError::Numerical("rotating_drum: no sample had a free surface to fit");
  return EngineError::Ok();
}

}  // namespace

EngineError ValidateRotatingDrum(const RotatingDrumConfig& c) {
  if (EngineError e = ValidateParticles(c.particles, "rotating_drum.particles"); !e.ok()) return e;
  if (!(c.gravity > 0.0)) return EngineError::Invalid("rotating_drum.gravity: must be > 0");
  if (!(c.radius > 0.0 && c.radius <= 1.0)) return EngineError::Invalid("rotating_drum.radius: must be in (0, 1] m");
  if (!(c.depth > 0.0 && c.depth <= 1.0)) return EngineError::Invalid("rotating_drum.depth: must be in (0, 1] m");
  if (c.wall_segments < 12 || c.wall_segments > 720)
    return EngineError::Invalid("rotating_drum.wall_segments: must be in [12, 720]");
  if (!(c.fill_fraction > 0.0 && c.fill_fraction < 1.0))
    return EngineError::Invalid(Format("rotating_drum.fill_fraction: must be in (0, 1), got %g", c.fill_fraction));
  if (!(c.packing_fraction > 0.0 && c.packing_fraction <= 0.74))
    return EngineError::Invalid("rotating_drum.packing_fraction: must be in (0, 0.74]");
  if (c.speeds_rpm.empty()) return EngineError::Invalid("rotating_drum.speeds_rpm: at least one is required");
  const double critical = CriticalDrumSpeedRpm(c.radius, c.gravity);
  for (double rpm : c.speeds_rpm) {
    if (!(rpm > 0.0)) return EngineError::Invalid(Format("rotating_drum.speeds_rpm: %g rpm must be > 0", rpm));
    if (rpm >= critical)
      return EngineError::Invalid(Format(
          "rotating_drum.speeds_rpm: %g rpm is at or past centrifuging; the critical speed "
          "n_c = (1/2 pi) sqrt(g/R) = %.4g rev/s (%.4g rpm) for R = %g m",
          rpm, critical / 60.0, critical, c.radius));
  }
  if (!(c.settle_time >= 0.0)) return EngineError::Invalid("rotating_drum.settle_time: must be >= 0");
  if (!(c.spin_up_revolutions >= 0.0))
    return EngineError::Invalid("rotating_drum.spin_up_revolutions: must be >= 0");
  if (!(c.measure_time > 0.0)) return EngineError::Invalid("rotating_drum.measure_time: must be > 0");
  if (!(c.sample_interval >= c.dem.time_step && c.sample_interval <= c.measure_time))
    return EngineError::Invalid("rotating_drum.sample_interval: must be in [time_step, measure_time]");
  if (!(c.profile_half_width > 0.0 && c.profile_half_width < 1.0))
    return EngineError::Invalid("rotating_drum.profile_half_width: must be in (0, 1)");
  if (!(c.end_cap_sliding_friction >= 0.0))
    return EngineError::Invalid("rotating_drum.end_cap_sliding_friction: must be >= 0");
  if (c.seeds.empty()) return EngineError::Invalid("rotating_drum.seeds: at least one is required");
  if (c.threads < 1) return EngineError::Invalid("rotating_drum.threads: must be >= 1");
  return EngineError::Ok();
}

EngineError RunRotatingDrum(const RotatingDrumConfig& c, RunObserver& observer, RotatingDrumResult* out) {
  *out = RotatingDrumResult{};
  if (EngineError e = ValidateRotatingDrum(c); !e.ok()) return e;
  out->critical_speed_rpm = CriticalDrumSpeedRpm(c.radius, c.gravity);
  for (double rpm : c.speeds_rpm) {
    std::vector<double> angles, centroid_angles;
    for (uint64_t seed : c.seeds) {
      RotatingDrumPoint p;
      if (EngineError e = RunPoint(c, rpm, seed, observer, &p); !e.ok()) return e;
      angles.push_back(p.angle_deg);
      centroid_angles.push_back(p.centroid_angle_deg);
      out->points.push_back(p);
    }
    const SampleSpread s = Spread(angles);
    out->speeds.push_back({rpm, s.mean, s.std, Spread(centroid_angles).mean});
  }
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
