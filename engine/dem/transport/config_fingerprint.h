// The parts of a run's config fingerprint that every DEM run of the sorter scene shares
// (transport study, sorting run): the scene geometry and the DEM settings. One writer so
// that a setting added to either struct cannot be missed by one run's fingerprint: a
// checkpoint resumed under another value of it would continue with other physics.
#pragma once

#include "engine/core/state_stream.h"
#include "engine/dem/transport/dem_settings.h"
#include "engine/geometry/sorter_scene_geometry.h"

namespace sorter::engine::dem {

inline void WriteSceneGeometryFingerprint(const geometry::SorterSceneGeometryConfig& g, StateWriter* w) {
  for (double v : {g.belt_length, g.belt_width, g.belt_velocity, g.side_wall_height, g.chute_length, g.chute_angle_deg,
                   g.chute_lower_edge_x, g.chute_lower_edge_z, g.chute_side_wall_height}) {
    w->Pod(v);
  }
  w->String(g.belt_material);
  w->String(g.wall_material);
  w->Bool(g.chute_side_walls);
}

// The contact law's models, the material pair table (in its order), the numbers and gravity.
inline void WriteDemSettingsFingerprint(const DemSettings& d, double gravity, StateWriter* w) {
  const ContactModelNames& m = d.contact_models;
  for (const std::string* s : {&m.normal, &m.normal_variant, &m.tangential, &m.rolling}) w->String(*s);
  w->Vector(d.pairs.entries(), [](StateWriter& o, const MaterialPairEntry& e) {
    o.String(e.a);
    o.String(e.b);
    o.Pod(e.values.restitution);
    o.Pod(e.values.sliding_friction);
    o.Pod(e.values.rolling_friction);
  });
  for (double v : {d.contact_time, d.time_step, d.min_steps_per_contact, d.skin, d.poisson_ratio, gravity}) w->Pod(v);
  for (double v : {d.young_modulus, d.hertz_check_speed}) w->Pod(v);
  w->Vector(d.elasticity, [](StateWriter& o, const MaterialElasticity& e) {
    o.String(e.material);
    o.Pod(e.young_modulus);
    o.Pod(e.poisson_ratio);
  });
}

}  // namespace sorter::engine::dem
