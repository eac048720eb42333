#include "scenario/scenario_convert.h"

namespace sorter::scenario {
namespace {

engine::Range RangeOr(const v1::Range& r, bool has, engine::Range fallback) {
  return has ? engine::Range{r.min(), r.max()} : fallback;
}

engine::Integrator ToIntegrator(v1::Integrator i, engine::Integrator fallback) {
  switch (i) {
    case v1::INTEGRATOR_FORWARD_EULER: return engine::Integrator::kForwardEuler;
    case v1::INTEGRATOR_HEUN: return engine::Integrator::kHeun;
    case v1::INTEGRATOR_RK4: return engine::Integrator::kRungeKutta4;
    case v1::INTEGRATOR_DORMAND_PRINCE45: return engine::Integrator::kDormandPrince45;
    default: return fallback;
  }
}

v1::Integrator FromIntegrator(engine::Integrator i) {
  switch (i) {
    case engine::Integrator::kForwardEuler: return v1::INTEGRATOR_FORWARD_EULER;
    case engine::Integrator::kHeun: return v1::INTEGRATOR_HEUN;
    case engine::Integrator::kRungeKutta4: return v1::INTEGRATOR_RK4;
    case engine::Integrator::kDormandPrince45: return v1::INTEGRATOR_DORMAND_PRINCE45;
  }
  return v1::INTEGRATOR_UNSPECIFIED;
}

engine::JetSourceModel ToJetSource(v1::JetSource j) {
  switch (j) {
    case v1::JET_SOURCE_SONIC_AT_AMBIENT_DENSITY: return engine::JetSourceModel::kSonicAtAmbientDensity;
    case v1::JET_SOURCE_INCOMPRESSIBLE_GAUGE: return engine::JetSourceModel::kIncompressibleGauge;
    case v1::JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE: return engine::JetSourceModel::kIncompressibleAbsolute;
    default: return engine::JetSourceModel::kChokedMomentum;
  }
}

v1::JetSource FromJetSource(engine::JetSourceModel j) {
  switch (j) {
    case engine::JetSourceModel::kChokedMomentum: return v1::JET_SOURCE_CHOKED_MOMENTUM;
    case engine::JetSourceModel::kSonicAtAmbientDensity: return v1::JET_SOURCE_SONIC_AT_AMBIENT_DENSITY;
    case engine::JetSourceModel::kIncompressibleGauge: return v1::JET_SOURCE_INCOMPRESSIBLE_GAUGE;
    case engine::JetSourceModel::kIncompressibleAbsolute: return v1::JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE;
  }
  return v1::JET_SOURCE_UNSPECIFIED;
}

void SetRange(v1::Range* r, engine::Range v) {
  r->set_min(v.lo);
  r->set_max(v.hi);
}

}  // namespace

engine::RepresentativePairing ToPairing(v1::RepresentativePairing p) {
  return p == v1::REPRESENTATIVE_PAIRING_PHYSICAL ? engine::RepresentativePairing::kPhysical
                                                  : engine::RepresentativePairing::kEnvelope;
}

v1::RepresentativePairing FromPairing(engine::RepresentativePairing p) {
  return p == engine::RepresentativePairing::kPhysical ? v1::REPRESENTATIVE_PAIRING_PHYSICAL
                                                       : v1::REPRESENTATIVE_PAIRING_ENVELOPE;
}

#define SORTER_OR(msg, field, fallback) ((msg).has_##field() ? (msg).field() : (fallback))

bool ToAdjustmentStudyConfig(const v1::Scenario& s, engine::AdjustmentStudyConfig* out, std::string* error) {
  if (s.run_case() != v1::Scenario::kAdjustment) {
    *error = "scenario.run: this worker runs `adjustment` scenarios only";
    return false;
  }
  engine::AdjustmentStudyConfig c = engine::DefaultAdjustmentStudyConfig();
  c.seed = SORTER_OR(s, seed, c.seed);
  c.threads = static_cast<int>(SORTER_OR(s, threads, static_cast<uint32_t>(c.threads)));
  c.physics.gravity = SORTER_OR(s, gravity, c.physics.gravity);
  c.physics.air_density = SORTER_OR(s.air(), density, c.physics.air_density);

  const v1::NozzleBar& nb = s.sorter().nozzle_bar();
  c.nozzle.x = SORTER_OR(nb, x, c.nozzle.x);
  c.nozzle.z = SORTER_OR(nb, z, c.nozzle.z);
  c.nozzle.jet_angle_deg = SORTER_OR(nb, jet_angle_deg, c.nozzle.jet_angle_deg);
  c.jet.outlet_diameter = SORTER_OR(nb, outlet_diameter, c.jet.outlet_diameter);
  c.jet.outlet_spacing = SORTER_OR(nb, outlet_spacing, c.jet.outlet_spacing);

  const v1::RejectContainer& rc = s.sorter().reject_container();
  c.reject.x = SORTER_OR(rc, x, c.reject.x);
  c.reject.z = SORTER_OR(rc, z, c.reject.z);
  c.reject.opening_angle_deg = SORTER_OR(rc, opening_angle_deg, c.reject.opening_angle_deg);
  c.reject.opening_length = SORTER_OR(rc, opening_length, c.reject.opening_length);
  c.reject.depth = SORTER_OR(rc, depth, c.reject.depth);

  const v1::AcceptContainer& ac = s.sorter().accept_container();
  c.accept.z = SORTER_OR(ac, z, c.accept.z);
  c.accept.opening_width = SORTER_OR(ac, opening_width, c.accept.opening_width);
  c.accept.depth = SORTER_OR(ac, depth, c.accept.depth);

  const v1::AnalyticTwinJet& j = s.jet().analytic_twin_jet();
  c.jet.supply_pressure_gauge = SORTER_OR(j, supply_pressure_gauge, c.jet.supply_pressure_gauge);
  c.jet.ambient_pressure = SORTER_OR(j, ambient_pressure, c.jet.ambient_pressure);
  c.jet.supply_temperature = SORTER_OR(j, supply_temperature, c.jet.supply_temperature);
  c.jet.exit_velocity = SORTER_OR(j, exit_velocity, c.jet.exit_velocity);
  c.jet.decay_constant = SORTER_OR(j, decay_constant, c.jet.decay_constant);
  c.jet.spread_rate = SORTER_OR(j, spread_rate, c.jet.spread_rate);
  c.jet.virtual_origin = SORTER_OR(j, virtual_origin, c.jet.virtual_origin);
  c.jet.field_length = SORTER_OR(j, field_length, c.jet.field_length);
  c.jet.cutoff_fraction = SORTER_OR(j, cutoff_fraction, c.jet.cutoff_fraction);
  c.jet.source = ToJetSource(j.source());

  c.materials.clear();
  for (const v1::Material& m : s.materials()) {
    engine::MaterialSpec spec;
    spec.name = m.name();
    spec.density = SORTER_OR(m, density, spec.density);
    spec.reject = m.particle_class() == v1::PARTICLE_CLASS_REJECT;
    spec.mass_min = m.mass_min();
    spec.mass_max = m.mass_max();
    spec.projection_area_min = m.projection_area_min();
    spec.projection_area_max = m.projection_area_max();
    spec.area_orientation_ratio = SORTER_OR(m, area_orientation_ratio, spec.area_orientation_ratio);
    spec.mass_count = static_cast<int>(SORTER_OR(m, representative_mass_count, static_cast<uint32_t>(spec.mass_count)));
    spec.pairing = ToPairing(s.adjustment().representative_pairing());
    for (const auto& r : m.representatives()) {
      spec.representatives.push_back({r.mass(), r.projection_area_min(), r.projection_area_max()});
    }
    for (const auto& p : m.particle_velocity_curve()) {
      spec.particle_velocity_curve.emplace_back(p.belt_velocity(), p.particle_velocity());
    }
    c.materials.push_back(std::move(spec));
  }

  const v1::AdjustmentRun& a = s.adjustment();
  if (a.belt_velocities_size() > 0) c.belt_velocities.assign(a.belt_velocities().begin(), a.belt_velocities().end());
  const v1::IntegrationSettings& in = a.integration();
  c.integration.integrator = ToIntegrator(in.integrator(), c.integration.integrator);
  c.integration.time_step = SORTER_OR(in, time_step, c.integration.time_step);
  c.integration.relative_tolerance = SORTER_OR(in, relative_tolerance, c.integration.relative_tolerance);
  c.integration.absolute_tolerance = SORTER_OR(in, absolute_tolerance, c.integration.absolute_tolerance);
  const v1::GeneticAlgorithm& ga = a.genetic_algorithm();
  c.ga.population = static_cast<int>(SORTER_OR(ga, population, static_cast<uint32_t>(c.ga.population)));
  c.ga.min_generations = static_cast<int>(SORTER_OR(ga, min_generations, static_cast<uint32_t>(c.ga.min_generations)));
  c.ga.max_generations = static_cast<int>(SORTER_OR(ga, max_generations, static_cast<uint32_t>(c.ga.max_generations)));
  c.ga.stall_generations =
      static_cast<int>(SORTER_OR(ga, stall_generations, static_cast<uint32_t>(c.ga.stall_generations)));
  c.ga.function_tolerance = SORTER_OR(ga, function_tolerance, c.ga.function_tolerance);
  const v1::ObjectiveWeights& w = a.weights();
  c.weights.distance = SORTER_OR(w, distance, c.weights.distance);
  c.weights.crossing = SORTER_OR(w, crossing, c.weights.crossing);
  c.weights.angle = SORTER_OR(w, angle, c.weights.angle);
  c.weights.duration = SORTER_OR(w, duration, c.weights.duration);
  c.target_outlet_distance = SORTER_OR(a, target_outlet_distance, c.target_outlet_distance);
  c.clearance = SORTER_OR(a, clearance, c.clearance);
  c.opening_margin = SORTER_OR(a, opening_margin, c.opening_margin);
  c.physics.air_drag_in_free_flight = SORTER_OR(a, air_drag_in_free_flight, c.physics.air_drag_in_free_flight);
  c.physics.drag_coefficient = SORTER_OR(a, drag_coefficient, c.physics.drag_coefficient);
  c.geometry_bounds.d_alpha_deg = RangeOr(a.delta_alpha_deg(), a.has_delta_alpha_deg(), c.geometry_bounds.d_alpha_deg);
  c.geometry_bounds.d_beta_deg = RangeOr(a.delta_beta_deg(), a.has_delta_beta_deg(), c.geometry_bounds.d_beta_deg);
  c.geometry_bounds.d_x_c = RangeOr(a.delta_x_c(), a.has_delta_x_c(), c.geometry_bounds.d_x_c);
  c.geometry_bounds.d_x_n = RangeOr(a.delta_x_n(), a.has_delta_x_n(), c.geometry_bounds.d_x_n);
  c.timing_bounds.duration = RangeOr(a.activation_duration(), a.has_activation_duration(), c.timing_bounds.duration);
  c.timing_bounds.offset = RangeOr(a.activation_offset(), a.has_activation_offset(), c.timing_bounds.offset);
  const v1::WorkPrecisionStudy& wp = a.work_precision();
  c.work_precision.enabled = SORTER_OR(wp, enabled, c.work_precision.enabled);
  c.work_precision.belt_velocity = SORTER_OR(wp, belt_velocity, c.work_precision.belt_velocity);
  if (!wp.material().empty()) c.work_precision.material = wp.material();
  if (wp.time_steps_size() > 0) c.work_precision.time_steps.assign(wp.time_steps().begin(), wp.time_steps().end());
  if (wp.tolerances_size() > 0) c.work_precision.tolerances.assign(wp.tolerances().begin(), wp.tolerances().end());
  // No step given: 1 ms, or less where the particles need it (the effective scenario then
  // spells the step out).
  if (!in.has_time_step()) c = engine::WithDefaultTimeStep(std::move(c));
  *out = std::move(c);
  return true;
}

#undef SORTER_OR

void SetAnalyticTwinJet(const engine::TwinJetConfig& jet, v1::AnalyticTwinJet* j) {
  j->set_supply_pressure_gauge(jet.supply_pressure_gauge);
  j->set_ambient_pressure(jet.ambient_pressure);
  j->set_supply_temperature(jet.supply_temperature);
  // A derived exit velocity is not spelled out: given, it would override the source (and its
  // equivalent diameter); the resolved numbers are in the results' provenance.
  if (jet.exit_velocity > 0.0) j->set_exit_velocity(jet.exit_velocity);
  j->set_source(FromJetSource(jet.source));
  j->set_decay_constant(jet.decay_constant);
  j->set_spread_rate(jet.spread_rate);
  j->set_virtual_origin(jet.virtual_origin);
  j->set_field_length(jet.field_length);
  j->set_cutoff_fraction(jet.cutoff_fraction);
}

v1::Scenario FromAdjustmentStudyConfig(const engine::AdjustmentStudyConfig& c, const v1::Scenario& original) {
  v1::Scenario s;
  s.set_name(original.name());
  s.set_description(original.description());
  *s.mutable_sorter()->mutable_belt() = original.sorter().belt();
  *s.mutable_sorting() = original.sorting();
  s.set_seed(c.seed);
  s.set_threads(static_cast<uint32_t>(c.threads));
  s.set_gravity(c.physics.gravity);
  s.mutable_air()->set_density(c.physics.air_density);
  s.mutable_air()->set_viscosity(original.air().has_viscosity() ? original.air().viscosity() : 1.8e-5);

  v1::NozzleBar* nb = s.mutable_sorter()->mutable_nozzle_bar();
  const v1::NozzleBar& onb = original.sorter().nozzle_bar();
  nb->set_nozzle_count(onb.has_nozzle_count() ? onb.nozzle_count() : 32);
  nb->set_pitch(onb.has_pitch() ? onb.pitch() : 0.005);
  nb->set_outlet_diameter(c.jet.outlet_diameter);
  nb->set_outlet_spacing(c.jet.outlet_spacing);
  nb->set_x(c.nozzle.x);
  nb->set_z(c.nozzle.z);
  nb->set_jet_angle_deg(c.nozzle.jet_angle_deg);
  v1::RejectContainer* rc = s.mutable_sorter()->mutable_reject_container();
  rc->set_x(c.reject.x);
  rc->set_z(c.reject.z);
  rc->set_opening_angle_deg(c.reject.opening_angle_deg);
  rc->set_opening_length(c.reject.opening_length);
  rc->set_depth(c.reject.depth);
  v1::AcceptContainer* ac = s.mutable_sorter()->mutable_accept_container();
  ac->set_z(c.accept.z);
  ac->set_opening_width(c.accept.opening_width);
  ac->set_depth(c.accept.depth);

  SetAnalyticTwinJet(c.jet, s.mutable_jet()->mutable_analytic_twin_jet());

  for (const engine::MaterialSpec& m : c.materials) {
    v1::Material* pm = s.add_materials();
    pm->set_name(m.name);
    pm->set_density(m.density);
    pm->set_particle_class(m.reject ? v1::PARTICLE_CLASS_REJECT : v1::PARTICLE_CLASS_ACCEPT);
    pm->set_mass_min(m.mass_min);
    pm->set_mass_max(m.mass_max);
    pm->set_projection_area_min(m.projection_area_min);
    pm->set_projection_area_max(m.projection_area_max);
    pm->set_area_orientation_ratio(m.area_orientation_ratio);
    pm->set_representative_mass_count(static_cast<uint32_t>(m.mass_count));
    for (const auto& r : m.representatives) {
      auto* pr = pm->add_representatives();
      pr->set_mass(r.mass);
      pr->set_projection_area_min(r.projection_area_min);
      pr->set_projection_area_max(r.projection_area_max);
    }
    for (const auto& [belt, particle] : m.particle_velocity_curve) {
      auto* p = pm->add_particle_velocity_curve();
      p->set_belt_velocity(belt);
      p->set_particle_velocity(particle);
    }
  }

  v1::AdjustmentRun* a = s.mutable_adjustment();
  a->set_representative_pairing(FromPairing(c.materials.empty() ? engine::RepresentativePairing::kEnvelope
                                                                : c.materials.front().pairing));
  for (double v : c.belt_velocities) a->add_belt_velocities(v);
  a->mutable_integration()->set_integrator(FromIntegrator(c.integration.integrator));
  a->mutable_integration()->set_time_step(c.integration.time_step);
  a->mutable_integration()->set_relative_tolerance(c.integration.relative_tolerance);
  a->mutable_integration()->set_absolute_tolerance(c.integration.absolute_tolerance);
  v1::GeneticAlgorithm* ga = a->mutable_genetic_algorithm();
  ga->set_population(static_cast<uint32_t>(c.ga.population));
  ga->set_min_generations(static_cast<uint32_t>(c.ga.min_generations));
  ga->set_max_generations(static_cast<uint32_t>(c.ga.max_generations));
  ga->set_stall_generations(static_cast<uint32_t>(c.ga.stall_generations));
  ga->set_function_tolerance(c.ga.function_tolerance);
  a->mutable_weights()->set_distance(c.weights.distance);
  a->mutable_weights()->set_crossing(c.weights.crossing);
  a->mutable_weights()->set_angle(c.weights.angle);
  a->mutable_weights()->set_duration(c.weights.duration);
  a->set_target_outlet_distance(c.target_outlet_distance);
  a->set_clearance(c.clearance);
  a->set_opening_margin(c.opening_margin);
  a->set_air_drag_in_free_flight(c.physics.air_drag_in_free_flight);
  a->set_drag_coefficient(c.physics.drag_coefficient);
  SetRange(a->mutable_delta_alpha_deg(), c.geometry_bounds.d_alpha_deg);
  SetRange(a->mutable_delta_beta_deg(), c.geometry_bounds.d_beta_deg);
  SetRange(a->mutable_delta_x_c(), c.geometry_bounds.d_x_c);
  SetRange(a->mutable_delta_x_n(), c.geometry_bounds.d_x_n);
  SetRange(a->mutable_activation_duration(), c.timing_bounds.duration);
  SetRange(a->mutable_activation_offset(), c.timing_bounds.offset);
  v1::WorkPrecisionStudy* wp = a->mutable_work_precision();
  wp->set_enabled(c.work_precision.enabled);
  wp->set_belt_velocity(c.work_precision.belt_velocity);
  wp->set_material(c.work_precision.material);
  for (double h : c.work_precision.time_steps) wp->add_time_steps(h);
  for (double t : c.work_precision.tolerances) wp->add_tolerances(t);
  return s;
}

}  // namespace sorter::scenario
