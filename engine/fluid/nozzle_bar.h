// The nozzle bar's air field in the world frame (PHYSICS.md §1, §4): one single-nozzle
// field tiled `nozzle_count` times along y, as the seed "concatenates" its CFD box.
//
//   y_first = y_centre - count pitch / 2
//   nozzle k owns the slab  y_first + k pitch <= y < y_first + (k + 1) pitch
//   and its centre (the origin of its nozzle frame) is (outlet_x, y_first + (k + 1/2) pitch, outlet_z)
//
// A point in slab k feels only nozzle k's field, in k's frame, scaled by that valve's
// opening fraction s_k in [0, 1] (the linear ramp of a lagged valve). Neighbours do not
// add: the tiling is the seed's, and it truncates each nozzle's jet at its slab faces even
// where a real jet would spread into the next slab (beyond ~5 cm the default jet is wider
// than 5 mm). Scaling: the velocity is scaled by s_k (our choice; a half-open valve gives
// half the speed everywhere in its jet).
//
// Frame: the jet axis lies in the x-z plane at elevation beta (jet_angle_deg) above +x,
// as in engine/adjust/sorter_geometry_2d.h:
//
//   a = (cos beta, 0, sin beta),  y = (0, 1, 0),  n = a x y = (-sin beta, 0, cos beta)
//
// so n is JetPose's 2D normal (the axis turned +90 deg) and the bar's y = const slice
// through a nozzle centre is the 2D adjustment model's plane.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "engine/core/engine_error.h"
#include "engine/fluid/single_nozzle_field.h"

namespace sorter::engine::fluid {

struct NozzleBarConfig {
  int nozzle_count = 32;       // nozzles along y; default 32 (seed); REQUIRES >= 1
  double pitch = 5e-3;         // m, slab width of one nozzle; default 5 mm (seed); REQUIRES > 0
  double y_centre = 0.07;      // m, centre of the bar across the belt; default: belt centre
  double outlet_x = 0.004;     // m, nozzle centre x (default: NozzlePlacement's)
  double outlet_z = -0.0185;   // m, nozzle centre z (default: NozzlePlacement's)
  double jet_angle_deg = 29.6; // deg, beta: elevation of the axis above +x (default: seed's beta_i)
};

// InvalidConfig naming the field ("nozzle_bar.pitch: must be > 0 m").
EngineError ValidateNozzleBarConfig(const NozzleBarConfig& config);

class NozzleBar {
 public:
  // REQUIRES: ValidateNozzleBarConfig(config).ok(), field != nullptr.
  NozzleBar(const NozzleBarConfig& config, std::shared_ptr<const SingleNozzleField> field);

  // The nozzle whose slab holds y, or -1 off the bar.
  int NozzleAt(double y) const;

  // Air velocity at p_world (m/s, world frame). opening_fraction: one entry per nozzle, each
  // in [0, 1]. False (u_world untouched) off the bar, when the slab's nozzle is closed
  // (s_k = 0) or outside its field's coupling region.
  bool AirVelocity(const Eigen::Vector3d& p_world, const double* opening_fraction, Eigen::Vector3d* u_world) const;

  // World box around every slab's coupling region (clipped to the bar's y-extent): a point
  // outside it gets no air from any nozzle, whatever the valves do.
  Aabb CouplingBounds() const { return bounds_; }

  // Nozzle k's frame: centre (world, m) and the world->local rotation (rows a, y, n).
  Eigen::Vector3d NozzleCentre(int k) const;
  const Eigen::Matrix3d& WorldToLocal() const { return world_to_local_; }
  const NozzleBarConfig& config() const { return config_; }
  const SingleNozzleField& field() const { return *field_; }

 private:
  NozzleBarConfig config_;
  std::shared_ptr<const SingleNozzleField> field_;
  double y_first_;
  Eigen::Matrix3d world_to_local_;
  Aabb bounds_;
};

}  // namespace sorter::engine::fluid
