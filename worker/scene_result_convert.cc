#include "worker/scene_result_convert.h"

namespace sorter::worker {

v1::SceneResult ToSceneResult(const engine::dem::SceneRunResult& r, const engine::dem::SceneRunConfig& config) {
  v1::SceneResult out;
  for (const engine::dem::SceneSample& s : r.samples) {
    v1::SceneSampleRow* row = out.add_samples();
    row->set_time(s.time);
    row->set_kinetic_energy(s.kinetic_energy);
    row->set_potential_energy(s.potential_energy);
    row->set_clump_count(s.clump_count);
    row->set_contact_count(s.contact_count);
  }
  for (const engine::dem::SceneParticleState& p : r.particles) {
    v1::SceneParticleRow* row = out.add_particles();
    row->set_id(p.id);
    if (p.shape >= 0 && p.shape < static_cast<int>(config.shapes.size())) row->set_shape(config.shapes[p.shape].spheres.name);
    row->set_position_x(p.position.x());
    row->set_position_y(p.position.y());
    row->set_position_z(p.position.z());
    row->set_velocity_x(p.velocity.x());
    row->set_velocity_y(p.velocity.y());
    row->set_velocity_z(p.velocity.z());
    row->set_angular_velocity_x(p.angular_velocity.x());
    row->set_angular_velocity_y(p.angular_velocity.y());
    row->set_angular_velocity_z(p.angular_velocity.z());
    row->set_orientation_w(p.orientation.w());
    row->set_orientation_x(p.orientation.x());
    row->set_orientation_y(p.orientation.y());
    row->set_orientation_z(p.orientation.z());
  }
  for (const engine::dem::RemovedClump& c : r.removed) {
    v1::SceneRemovedRow* row = out.add_removed();
    row->set_id(c.id);
    row->set_time(c.time);
    row->set_position_x(c.position.x());
    row->set_position_y(c.position.y());
    row->set_position_z(c.position.z());
    row->set_velocity_x(c.velocity.x());
    row->set_velocity_y(c.velocity.y());
    row->set_velocity_z(c.velocity.z());
  }
  out.set_steps(r.steps);
  out.set_simulated_time(r.simulated_time);
  out.set_snapshot_frames(r.snapshot_frames);
  return out;
}

}  // namespace sorter::worker
