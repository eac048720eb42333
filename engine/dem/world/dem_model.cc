#include "engine/dem/world/dem_model.h"
#include "engine/core/format.h"
#include "engine/dem/contact/normal_hertz.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace sorter::engine::dem {
namespace {

// E and nu of material `code` (the config's default unless listed).
MaterialElasticity ElasticityOf(const DemModelConfig& config, const std::string& code) {
  for (const MaterialElasticity& e : config.elasticity) {
    if (e.material == code) return e;
  }
  return {code, config.young_modulus, config.poisson_ratio};
}

// The shortest Hertz contact of the scene at the check speed: every pair of shapes and
// every shape against every wall material, each shape with its largest sphere (t_c falls
// with R*, ~R*^-1/5, and rises with m*, ~m*^2/5). Returns an error naming the step's fix
// when dt does not resolve it.
EngineError CheckHertzStep(const DemModelConfig& config, const std::vector<PairCoefficients>& pairs,
                           const std::vector<int>& wall_materials) {
  const int n = static_cast<int>(config.materials.size());
  std::vector<double> scaled_duration(pairs.size(), 0.0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].params.effective_young_modulus > 0.0)
      scaled_duration[k] = HertzCutContact(pairs[k].hertz_damping).duration;
  }
  const double v0 = config.hertz_check_speed;
  double shortest = std::numeric_limits<double>::infinity();
  std::string which;
  auto consider = [&](int mat_a, int mat_b, double m_star, double r_star, const std::string& label) {
    const PairCoefficients& c = pairs[static_cast<size_t>(mat_a) * n + mat_b];
    if (!(c.params.effective_young_modulus > 0.0)) return;
    const double t = HertzContactTime(c.params.effective_young_modulus, r_star, m_star, v0,
                                      scaled_duration[static_cast<size_t>(mat_a) * n + mat_b]);
    if (t < shortest) {
      shortest = t;
      which = label + Format(" (E* = %.3g Pa)", c.params.effective_young_modulus);
    }
  };
  const auto& shapes = config.shapes;
  std::vector<double> r_max(shapes.size());
  for (size_t a = 0; a < shapes.size(); ++a) r_max[a] = *std::max_element(shapes[a].radii.begin(), shapes[a].radii.end());
  for (size_t a = 0; a < shapes.size(); ++a) {
    for (size_t b = a; b < shapes.size(); ++b) {
      consider(shapes[a].material, shapes[b].material, shapes[a].mass * shapes[b].mass / (shapes[a].mass + shapes[b].mass),
               r_max[a] * r_max[b] / (r_max[a] + r_max[b]),
               "shapes '" + shapes[a].name + "' and '" + shapes[b].name + "'");
    }
    for (int w : wall_materials) {
      consider(shapes[a].material, w, shapes[a].mass, r_max[a],
               "shape '" + shapes[a].name + "' on wall material '" + config.materials[w] + "'");
    }
  }
  if (!std::isfinite(shortest)) return EngineError::Ok();
  const double safe = shortest / config.min_steps_per_contact;
  if (config.time_step > safe * (1.0 + 1e-12)) {
    return EngineError::Numerical(Format(
        "dem.time_step = %.3g s resolves the shortest Hertz contact, %s at dem.hertz_check_speed = %.3g m/s, "
        "%.3g s, with only %.1f steps (at least %.0f needed); use a time step of at most %.3g s or a smaller "
        "dem.young_modulus (t_c ~ E^-2/5)",
        config.time_step, which.c_str(), v0, shortest, shortest / config.time_step, config.min_steps_per_contact,
        safe));
  }
  return EngineError::Ok();
}

}  // namespace

ClumpShape SingleSphere(double radius, double density, int material) {
  ClumpShape s;
  s.name = "sphere";
  s.offsets = {Eigen::Vector3d::Zero()};
  s.radii = {radius};
  s.mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  s.principal_moments = Eigen::Vector3d::Constant(0.4 * s.mass * radius * radius);
  s.material = material;
  return s;
}

int MaterialIndex(const DemModelConfig& config, const std::string& code) {
  const auto it = std::find(config.materials.begin(), config.materials.end(), code);
  return it == config.materials.end() ? -1 : static_cast<int>(it - config.materials.begin());
}

EngineError DemModel::Build(DemModelConfig config, DemModel* out) {
  DemModel m;
  if (EngineError e = MakeContactLaw(config.contact_models, &m.law_); !e.ok()) return e;
  if (!(config.time_step > 0.0) || !std::isfinite(config.time_step))
    return EngineError::Invalid("dem.time_step: must be > 0");
  if (!(config.contact_time > 0.0)) return EngineError::Invalid("dem.contact_time: must be > 0");
  if (!(config.max_speed >= 0.0) || !std::isfinite(config.max_speed))
    return EngineError::Invalid("dem.max_speed: must be >= 0 (0 = derived from the scene)");
  const bool hertz = m.law_.normal().name() == "hertz_mindlin";
  if (!(config.hertz_check_speed > 0.0) || !std::isfinite(config.hertz_check_speed))
    return EngineError::Invalid("dem.hertz_check_speed: must be > 0 m/s");
  // The stiffest contact lasts t_c (every pair is given the same duration), so it sets
  // the step: refuse rather than run an unstable or inaccurate scene. (Hertz contacts
  // have their own duration, checked once the shapes are known.)
  const double safe = config.contact_time / config.min_steps_per_contact;
  if (!hertz && config.time_step > safe * (1.0 + 1e-12)) {
    return EngineError::Numerical(Format(
        "dem.time_step = %.3g s resolves a %.3g s contact with only %.1f steps (at least %.0f needed); "
        "use a time step of at most %.3g s",
        config.time_step, config.contact_time, config.contact_time / config.time_step,
        config.min_steps_per_contact, safe));
  }
  const int n = static_cast<int>(config.materials.size());
  if (n == 0) return EngineError::Invalid("dem.materials: at least one is required");
  m.pairs_.resize(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      MaterialPairValues v;
      if (EngineError e = config.pairs.Lookup(config.materials[a], config.materials[b], &v); !e.ok()) {
        // Wall-wall pairs never touch; a missing one is fine.
        continue;
      }
      ContactPairParams p;
      p.restitution = v.restitution;
      p.sliding_friction = v.sliding_friction;
      p.rolling_friction = v.rolling_friction;
      p.contact_time = config.contact_time;
      p.poisson_ratio = config.poisson_ratio;
      const MaterialElasticity ea = ElasticityOf(config, config.materials[a]);
      const MaterialElasticity eb = ElasticityOf(config, config.materials[b]);
      if (ea.young_modulus > 0.0 && eb.young_modulus > 0.0) {
        p.effective_young_modulus =
            EffectiveYoungModulus(ea.young_modulus, ea.poisson_ratio, eb.young_modulus, eb.poisson_ratio);
        p.effective_shear_modulus =
            EffectiveShearModulus(ea.young_modulus, ea.poisson_ratio, eb.young_modulus, eb.poisson_ratio);
      }
      PairCoefficients c;
      if (EngineError e = m.law_.Prepare(p, &c); !e.ok()) {
        return EngineError::Invalid("dem.pairs (" + config.materials[a] + ", " + config.materials[b] + "): " + e.message);
      }
      m.pairs_[a * n + b] = c;
      m.pairs_[b * n + a] = c;
    }
  }
  // Every particle material needs a pair with every other particle material and every
  // wall material.
  std::vector<int> particle_materials, wall_materials;
  for (size_t s = 0; s < config.shapes.size(); ++s) {
    const ClumpShape& shape = config.shapes[s];
    if (shape.material < 0 || shape.material >= n)
      return EngineError::Invalid(Format("dem.shapes[%zu].material: no such material", s));
    if (shape.offsets.empty() || shape.offsets.size() != shape.radii.size() || shape.offsets.size() > 20)
      return EngineError::Invalid(Format("dem.shapes[%zu]: needs 1..20 spheres with one radius each", s));
    if (!(shape.mass > 0.0) || !(shape.principal_moments.minCoeff() > 0.0))
      return EngineError::Invalid(Format("dem.shapes[%zu]: mass and principal moments must be > 0", s));
    particle_materials.push_back(shape.material);
    m.smallest_moment_.push_back(shape.principal_moments.minCoeff());
    for (double r : shape.radii) {
      if (!(r > 0.0)) return EngineError::Invalid(Format("dem.shapes[%zu]: radii must be > 0", s));
      m.largest_radius_ = std::max(m.largest_radius_, r);
    }
  }
  int wall_count = 0;
  for (const auto& p : config.walls.plates) wall_count = std::max(wall_count, p.properties.id.value + 1);
  for (const auto& mesh : config.walls.meshes) wall_count = std::max(wall_count, mesh.properties.id.value + 1);
  m.wall_material_.assign(wall_count, -1);
  auto register_wall = [&](const geometry::WallProperties& w) -> EngineError {
    const int mat = MaterialIndex(config, w.material);
    if (mat < 0) return EngineError::Invalid("dem.walls[" + w.name + "].material: unknown material '" + w.material + "'");
    m.wall_material_[w.id.value] = mat;
    wall_materials.push_back(mat);
    return EngineError::Ok();
  };
  for (const auto& p : config.walls.plates) {
    if (EngineError e = register_wall(p.properties); !e.ok()) return e;
  }
  for (const auto& mesh : config.walls.meshes) {
    if (EngineError e = register_wall(mesh.properties); !e.ok()) return e;
  }
  MaterialPairValues unused;
  for (int a : particle_materials) {
    for (int b : particle_materials) {
      if (EngineError e = config.pairs.Lookup(config.materials[a], config.materials[b], &unused); !e.ok()) return e;
    }
    for (int b : wall_materials) {
      if (EngineError e = config.pairs.Lookup(config.materials[a], config.materials[b], &unused); !e.ok()) return e;
    }
  }
  if (hertz) {
    std::sort(wall_materials.begin(), wall_materials.end());
    wall_materials.erase(std::unique(wall_materials.begin(), wall_materials.end()), wall_materials.end());
    for (const MaterialElasticity& e : config.elasticity) {
      if (MaterialIndex(config, e.material) < 0)
        return EngineError::Invalid("dem.elasticity: unknown material '" + e.material + "'");
    }
    if (EngineError e = CheckHertzStep(config, m.pairs_, wall_materials); !e.ok()) return e;
  }
  m.config_ = std::move(config);
  *out = std::move(m);
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
