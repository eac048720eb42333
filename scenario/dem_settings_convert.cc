#include "scenario/dem_settings_convert.h"

namespace sorter::scenario {

#define SORTER_OR(msg, field, fallback) ((msg).has_##field() ? (msg).field() : (fallback))

bool ToDemSettings(const v1::DemSettings& in, engine::dem::DemSettings* out, std::string* error) {
  engine::dem::DemSettings d;
  const v1::ContactModels& m = in.contact_models();
  if (!m.normal().empty()) d.contact_models.normal = m.normal();
  if (!m.normal_variant().empty()) d.contact_models.normal_variant = m.normal_variant();
  if (!m.tangential().empty()) {
    d.contact_models.tangential = m.tangential();
  } else if (d.contact_models.normal == "hertz_mindlin") {
    d.contact_models.tangential = "mindlin_no_slip";  // Hertz-Mindlin is the pair (dem.proto)
  }
  if (!m.rolling().empty()) d.contact_models.rolling = m.rolling();
  engine::ContactLaw probe;
  if (const engine::EngineError e = engine::MakeContactLaw(d.contact_models, &probe); !e.ok()) {
    *error = "dem.contact_models: " + e.message;
    return false;
  }
  for (const v1::MaterialPair& p : in.pairs()) {
    d.pairs.Set(p.a(), p.b(), {p.restitution(), p.sliding_friction(), p.rolling_friction()});
  }
  d.contact_time = SORTER_OR(in, contact_time, d.contact_time);
  d.time_step = SORTER_OR(in, time_step, d.time_step);
  d.min_steps_per_contact = SORTER_OR(in, min_steps_per_contact, d.min_steps_per_contact);
  d.skin = SORTER_OR(in, skin, d.skin);
  d.poisson_ratio = SORTER_OR(in, poisson_ratio, d.poisson_ratio);
  d.young_modulus = SORTER_OR(in, young_modulus, d.young_modulus);
  d.hertz_check_speed = SORTER_OR(in, hertz_check_speed, d.hertz_check_speed);
  for (const v1::MaterialElasticity& e : in.elasticity()) {
    d.elasticity.push_back({e.material(), e.young_modulus(), SORTER_OR(e, poisson_ratio, d.poisson_ratio)});
  }
  *out = std::move(d);
  return true;
}

v1::DemSettings FromDemSettings(const engine::dem::DemSettings& d) {
  v1::DemSettings out;
  v1::ContactModels* m = out.mutable_contact_models();
  m->set_normal(d.contact_models.normal);
  m->set_normal_variant(d.contact_models.normal_variant);
  m->set_tangential(d.contact_models.tangential);
  m->set_rolling(d.contact_models.rolling);
  for (const engine::MaterialPairEntry& e : d.pairs.entries()) {
    v1::MaterialPair* p = out.add_pairs();
    p->set_a(e.a);
    p->set_b(e.b);
    p->set_restitution(e.values.restitution);
    p->set_sliding_friction(e.values.sliding_friction);
    p->set_rolling_friction(e.values.rolling_friction);
  }
  out.set_contact_time(d.contact_time);
  out.set_time_step(d.time_step);
  out.set_min_steps_per_contact(d.min_steps_per_contact);
  out.set_skin(d.skin);
  out.set_poisson_ratio(d.poisson_ratio);
  out.set_young_modulus(d.young_modulus);
  out.set_hertz_check_speed(d.hertz_check_speed);
  for (const engine::dem::MaterialElasticity& e : d.elasticity) {
    v1::MaterialElasticity* m = out.add_elasticity();
    m->set_material(e.material);
    m->set_young_modulus(e.young_modulus);
    m->set_poisson_ratio(e.poisson_ratio);
  }
  return out;
}

}  // namespace sorter::scenario
