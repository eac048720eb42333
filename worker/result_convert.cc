#include "worker/result_convert.h"

namespace sorter::worker {

v1::AdjustmentResult ToAdjustmentResult(const engine::AdjustmentStudyResult& r) {
  v1::AdjustmentResult out;
  for (const engine::AdjustmentRow& e : r.rows) {
    v1::AdjustmentRow* p = out.add_rows();
    p->set_material(e.material);
    p->set_belt_velocity(e.belt_velocity);
    p->set_particle_velocity(e.particle_velocity);
    p->set_delta_alpha_deg(e.d_alpha_deg);
    p->set_delta_beta_deg(e.d_beta_deg);
    p->set_delta_x_c(e.d_x_c);
    p->set_delta_x_n(e.d_x_n);
    p->set_alpha_deg(e.alpha_deg);
    p->set_beta_deg(e.beta_deg);
    p->set_x_c(e.x_c);
    p->set_x_n(e.x_n);
    p->set_activation_duration(e.activation_duration);
    p->set_activation_offset(e.activation_offset);
    p->set_edge_x(e.edge_x);
    p->set_activation_x(e.activation_x);
    p->set_accept_x(e.accept_x);
    p->set_objective_geometry(e.objective_geometry);
    p->set_objective_timing(e.objective_timing);
    p->set_term_distance(e.term_distance);
    p->set_term_crossing(e.term_crossing);
    p->set_term_angle(e.term_angle);
    p->set_particle_count(e.particle_count);
    p->set_hits_geometry(e.hits_geometry);
    p->set_hits_timing(e.hits_timing);
    p->set_generations_geometry(e.generations_geometry);
    p->set_generations_timing(e.generations_timing);
    p->set_evaluations(e.evaluations);
    p->set_deflection_angle_deg(e.deflection_angle_deg);
  }
  for (const engine::MaterialParticles& m : r.particles) {
    for (const engine::RepresentativeParticle& rp : m.particles) {
      v1::RepresentativeParticleRow* p = out.add_particles();
      p->set_material(m.material);
      p->set_mass(rp.mass);
      p->set_projection_area_min(rp.projection_area_min);
      p->set_projection_area_max(rp.projection_area_max);
    }
  }
  const engine::WorkPrecisionResult& wp = r.work_precision;
  v1::WorkPrecision* w = out.mutable_work_precision();
  w->set_material(wp.material);
  w->set_belt_velocity(wp.belt_velocity);
  w->set_particle_velocity(wp.particle_velocity);
  w->set_reference_uncertainty(wp.reference_uncertainty);
  for (const engine::WorkPrecisionRow& e : wp.rows) {
    v1::WorkPrecisionRow* p = w->add_rows();
    p->set_integrator(e.integrator);
    p->set_time_step(e.time_step);
    p->set_tolerance(e.tolerance);
    p->set_end_point_error(e.end_point_error);
    p->set_wall_time_seconds(e.wall_time_seconds);
    p->set_steps(e.steps);
    p->set_observed_order(e.observed_order);
    p->set_seed_setting(e.seed_setting);
  }
  return out;
}

engine::AdjustmentRow FromAdjustmentRow(const v1::AdjustmentRow& p) {
  engine::AdjustmentRow e;
  e.material = p.material();
  e.belt_velocity = p.belt_velocity();
  e.particle_velocity = p.particle_velocity();
  e.d_alpha_deg = p.delta_alpha_deg();
  e.d_beta_deg = p.delta_beta_deg();
  e.d_x_c = p.delta_x_c();
  e.d_x_n = p.delta_x_n();
  e.alpha_deg = p.alpha_deg();
  e.beta_deg = p.beta_deg();
  e.x_c = p.x_c();
  e.x_n = p.x_n();
  e.activation_duration = p.activation_duration();
  e.activation_offset = p.activation_offset();
  e.edge_x = p.edge_x();
  e.activation_x = p.activation_x();
  e.accept_x = p.accept_x();
  e.objective_geometry = p.objective_geometry();
  e.objective_timing = p.objective_timing();
  e.term_distance = p.term_distance();
  e.term_crossing = p.term_crossing();
  e.term_angle = p.term_angle();
  e.particle_count = p.particle_count();
  e.hits_geometry = p.hits_geometry();
  e.hits_timing = p.hits_timing();
  e.generations_geometry = p.generations_geometry();
  e.generations_timing = p.generations_timing();
  e.evaluations = p.evaluations();
  e.deflection_angle_deg = p.deflection_angle_deg();
  return e;
}

}  // namespace sorter::worker
