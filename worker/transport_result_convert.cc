#include "worker/transport_result_convert.h"

namespace sorter::worker {

v1::TransportResult ToTransportResult(const engine::dem::TransportStudyResult& r) {
  v1::TransportResult out;
  for (const engine::dem::TransportEdgeStats& e : r.edge) {
    v1::TransportEdgeRow* p = out.add_edge();
    p->set_belt_velocity(e.belt_velocity);
    p->set_mass_flow(e.mass_flow);
    p->set_material(e.material);
    p->set_count(e.count);
    p->set_mass_flow_at_edge(e.mass_flow_at_edge);
    p->set_mean_velocity(e.mean_velocity);
    p->set_velocity_std(e.velocity_std);
    p->set_velocity_p05(e.velocity_p05);
    p->set_velocity_p95(e.velocity_p95);
    p->set_mean_lateral_velocity(e.mean_lateral_velocity);
    p->set_occupancy(e.occupancy);
    p->set_slip(e.slip);
  }
  for (const engine::dem::TransportPointSummary& e : r.points) {
    v1::TransportPointRow* p = out.add_points();
    p->set_belt_velocity(e.belt_velocity);
    p->set_mass_flow(e.mass_flow);
    p->set_occupancy(e.occupancy);
    p->set_occupancy_std(e.occupancy_std);
    p->set_inserted(e.inserted);
    p->set_crossed(e.crossed);
    p->set_lost(e.lost);
    p->set_inlet_deferred(e.inlet_deferred);
    p->set_peak_clumps(e.peak_clumps);
    p->set_steps(e.steps);
    p->set_sphere_steps(e.sphere_steps);
    p->set_wall_time_seconds(e.wall_time_seconds);
    p->set_sphere_steps_per_second(e.sphere_steps_per_second);
  }
  for (const engine::dem::TransportHistogramBin& e : r.histogram) {
    v1::TransportHistogramRow* p = out.add_histogram();
    p->set_belt_velocity(e.belt_velocity);
    p->set_mass_flow(e.mass_flow);
    p->set_material(e.material);
    p->set_velocity_lo(e.velocity_lo);
    p->set_velocity_hi(e.velocity_hi);
    p->set_count(e.count);
    p->set_fraction(e.fraction);
  }
  for (const engine::dem::TransportTimeSample& e : r.time_series) {
    v1::TransportTimeRow* p = out.add_time_series();
    p->set_belt_velocity(e.belt_velocity);
    p->set_mass_flow(e.mass_flow);
    p->set_time(e.time);
    p->set_material(e.material);
    p->set_crossings(e.crossings);
    p->set_mean_velocity(e.mean_velocity);
    p->set_occupancy(e.occupancy);
    p->set_clumps_in_scene(e.clumps_in_scene);
  }
  return out;
}

}  // namespace sorter::worker
