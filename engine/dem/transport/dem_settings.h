// The DEM settings every DEM run shares (transport, scene, later sorting): the contact
// law, the contact time, the step and the material pair table. One struct so that the
// worker maps them once and each run builds its DemModelConfig the same way.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/material_pairs.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

struct DemSettings {
  ContactModelNames contact_models;             // default: corrected linear spring-dashpot, Coulomb, constant torque
  MaterialPairTable pairs = SeedMaterialPairTable();  // default: seed Tab. 1
  double contact_time = 5e-4;           // s, t_c of every pair (seed §3.3)
  double time_step = 1e-5;              // s (seed: 50 steps per contact)
  double min_steps_per_contact = 20.0;  // t_c / dt must reach this
  // m, Verlet skin. Belt runs move every particle at 1-3 m/s, so the list's validity
  // (no sphere farther than skin/2 from where the list was built) lasts skin / (2 v dt)
  // steps: 0.5 mm gave a rebuild every 3-8 steps and 39 % of a 250 g/s run in the
  // rebuild. 2 mm (about half a particle's diameter) costs more list entries per sphere
  // but ran the seed's 100 g/s run 1.23x faster than 0.5 mm (1 mm 1.15x, 3 mm 1.25x;
  // docs/dem-performance.md, "Open scenes"). The list is conservative: the contacts are
  // the same for any skin.
  double skin = 2e-3;
  double poisson_ratio = 0.25;          // for k_t (PHYSICS.md §3, our choice)
  // Hertz-Mindlin only (dem_model.h): every material's E unless listed, the per-material
  // E and nu, and the impact speed of the step check.
  double young_modulus = 5e7;           // Pa
  std::vector<MaterialElasticity> elasticity;
  double hertz_check_speed = 3.0;       // m/s
};

// Copies the settings and gravity into a model config; materials, shapes, walls and the
// domain are the run's own.
inline void ApplyDemSettings(const DemSettings& d, const Eigen::Vector3d& gravity, DemModelConfig* m) {
  m->pairs = d.pairs;
  m->contact_models = d.contact_models;
  m->contact_time = d.contact_time;
  m->poisson_ratio = d.poisson_ratio;
  m->gravity = gravity;
  m->time_step = d.time_step;
  m->min_steps_per_contact = d.min_steps_per_contact;
  m->skin = d.skin;
  m->young_modulus = d.young_modulus;
  m->elasticity = d.elasticity;
  m->hertz_check_speed = d.hertz_check_speed;
}

}  // namespace sorter::engine::dem
