#include "engine/dem/calibration/calibration_particles.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/dem/transport/clump_shapes.h"

namespace sorter::engine::dem {

EngineError ValidateParticles(const CalibrationParticles& p, const std::string& field) {
  if (p.pair_code.empty()) return EngineError::Invalid(field + ".pair_code: must name a material of the pair table");
  if (p.library.templates.empty()) {
    if (!(p.sphere_radius >= 0.5e-3 && p.sphere_radius <= 20e-3))
      return EngineError::Invalid(field + ".sphere_radius: must be in [0.0005, 0.02] m");
    if (!(p.sphere_density > 0.0)) return EngineError::Invalid(field + ".sphere_density: must be > 0");
    return EngineError::Ok();
  }
  if (const std::string e = ValidateClumpLibrary(p.library); !e.empty())
    return EngineError::Invalid(field + ".library: " + e);
  if (!(p.library.density > 0.0)) return EngineError::Invalid(field + ".library.density: must be > 0");
  return EngineError::Ok();
}

ParticleShapes AppendParticleShapes(const CalibrationParticles& p, int material, std::vector<ClumpShape>* shapes) {
  ParticleShapes out;
  out.smallest_sphere = 1e300;
  auto add = [&](ClumpShape shape) {
    out.shapes.push_back(static_cast<int>(shapes->size()));
    out.bounding_radius = std::max(out.bounding_radius, BoundingRadius(shape));
    for (double r : shape.radii) out.smallest_sphere = std::min(out.smallest_sphere, r);
    out.mean_mass += shape.mass;
    shapes->push_back(std::move(shape));
  };
  if (p.library.templates.empty()) {
    add(SingleSphere(p.sphere_radius, p.sphere_density, material));
  } else {
    for (const ClumpTemplate& t : p.library.templates) add(ShapeFromTemplate(t, p.library.density, material));
  }
  out.mean_mass /= static_cast<double>(out.shapes.size());
  return out;
}

DemModelConfig BaseModelConfig(const DemSettings& dem, double gravity) {
  DemModelConfig c;
  c.pairs = dem.pairs;
  c.contact_models = dem.contact_models;
  c.contact_time = dem.contact_time;
  c.poisson_ratio = dem.poisson_ratio;
  c.gravity = Eigen::Vector3d(0.0, 0.0, -gravity);
  c.time_step = dem.time_step;
  c.min_steps_per_contact = dem.min_steps_per_contact;
  c.skin = dem.skin;
  return c;
}

EngineError FillLattice(const ParticleShapes& shapes, const geometry::Aabb& region,
                        const std::function<bool(const Eigen::Vector3d&)>& inside, long long count, uint64_t seed,
                        DemWorld* world, long long* placed) {
  *placed = 0;
  const double br = shapes.bounding_radius;
  const double spacing = 2.1 * br;
  const double jitter = 0.02 * br;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<size_t> pick(0, shapes.shapes.size() - 1);
  const Eigen::Vector3d lo = region.min + Eigen::Vector3d::Constant(1.05 * br);  // jitter stays clear
  const Eigen::Vector3d hi = region.max - Eigen::Vector3d::Constant(1.05 * br);
  for (double z = lo.z(); z <= hi.z() && *placed < count; z += spacing) {
    for (double y = lo.y(); y <= hi.y() && *placed < count; y += spacing) {
      for (double x = lo.x(); x <= hi.x() && *placed < count; x += spacing) {
        const Eigen::Vector3d centre(x, y, z);
        if (!inside(centre)) continue;
        const Eigen::Vector3d p = centre + jitter * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
        q.normalize();
        const int shape = shapes.shapes[pick(rng)];
        // A refusal means the point is taken (by the settled bed of an earlier batch).
        if (world->AddClump(shape, p, Eigen::Vector3d::Zero(), q, Eigen::Vector3d::Zero()).ok()) ++*placed;
      }
    }
  }
  return EngineError::Ok();
}

void SphereCentres(const DemModel& model, const DemState& state, const std::function<bool(size_t)>& keep,
                   std::vector<Eigen::Vector3d>* centres, std::vector<double>* radii) {
  centres->clear();
  radii->clear();
  for (size_t c = 0; c < state.size(); ++c) {
    if (!keep(c)) continue;
    const ClumpShape& shape = model.config().shapes[state.shape[c]];
    for (size_t s = 0; s < shape.radii.size(); ++s) {
      centres->push_back(state.position[c] + state.orientation[c] * shape.offsets[s]);
      radii->push_back(shape.radii[s]);
    }
  }
}

EngineError StepUntil(double until, DemWorld* world, RunObserver& observer) {
  long long n = 0;
  while (world->state().time < until - 1e-12) {
    if (EngineError e = world->Step(); !e.ok()) return e;
    if ((++n & 1023) == 0 && observer.ShouldStop()) return EngineError::Cancelled();
  }
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
