// The open cylinder of the static repose test, which must move while the world runs.
//
// A DemModel's walls are fixed for the life of the world, so a wall that is lifted
// cannot be a plate. The cylinder is instead a ring of columns of spheres, each column a
// clump of heavy spheres (10^6 times the particle density) whose motion is prescribed,
// as DEM-Engine moves its belts as a family of prescribed-motion clumps: after every step
// a ClumpForcing puts each column back on its path (at rest, then rising at lift_speed)
// with the identity orientation and no spin. The particles see an ordinary contact with
// a body of near-infinite mass, whose velocity is the lift velocity: the m* of the pair is
// the particle's mass, as for a wall.
//
//   top view                    side view of one column
//     o o o o                     o   spheres of radius r_w, centres 2.02 r_w apart
//   o         o                   o   (a gap of 0.02 r_w, far below any particle sphere)
//   o    R    o                   o
//   o         o                   o   bottom sphere 0.1 r_w above the floor
//     o o o o                   -----
//
// Columns stand on the circle of radius R + r_w (their inner surface touches R), also
// at least 2.02 r_w apart along it (whole columns: the gap between them may be larger,
// see CylinderLayout::column_gap); a column longer than 20 spheres (a clump's limit) is split
// into stacked clumps. The inner surface is bumpy on the scale of r_w: the cylinder is
// rough, not the polished tube of a lab. Its roughness acts only while the material fills
// and while the cylinder slides up; the pile forms on the floor after it has gone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {

struct CylinderOfSpheres {
  double inner_radius = 0.0;  // m, R
  double height = 0.0;        // m, at least this tall
  double sphere_radius = 0.0; // m, r_w
  Eigen::Vector2d axis_xy = Eigen::Vector2d::Zero();  // m
  double floor_z = 0.0;       // m
};

// A column of `spheres` spheres of radius r stacked along body z, 2.02 r apart, centred
// at its centre of mass, of density `density` and material index `material`.
ClumpShape ColumnShape(int spheres, double radius, double density, int material);

// Where the column clumps go: one entry per clump, all of shape `column_shape`.
struct CylinderLayout {
  int spheres_per_column = 0;
  std::vector<Eigen::Vector3d> centres;  // m, column centres of mass at rest
  double column_gap = 0.0;               // m, clear gap between neighbouring columns
};
CylinderLayout LayOutCylinder(const CylinderOfSpheres& cylinder);

// Holds the columns on their path: at rest until lift_start, then rising at lift_speed.
class CylinderLift : public ClumpForcing {
 public:
  // `first_id` is the id of the first column clump; the columns have consecutive ids.
  CylinderLift(uint32_t first_id, std::vector<Eigen::Vector3d> rest_centres, double lift_start, double lift_speed);

  void Apply(double time, double dt, DemState* state) override;
  double Lift(double time) const;  // m, how far the cylinder has risen at `time`
  uint32_t first_id() const { return first_id_; }
  size_t columns() const { return rest_.size(); }

 private:
  uint32_t first_id_;
  std::vector<Eigen::Vector3d> rest_;
  double lift_start_, lift_speed_;
};

}  // namespace sorter::engine::dem
