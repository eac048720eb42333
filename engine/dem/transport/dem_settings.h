// The DEM settings every DEM run shares (transport, scene, later sorting): the contact
// law, the contact time, the step and the material pair table. One struct so that the
// worker maps them once and each run builds its DemModelConfig the same way.
#pragma once

#include <Eigen/Core>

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
  double skin = 0.5e-3;                 // m, Verlet skin
  double poisson_ratio = 0.25;          // for k_t (PHYSICS.md §3, our choice)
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
}

}  // namespace sorter::engine::dem
