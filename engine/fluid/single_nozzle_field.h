// The frozen air velocity of ONE nozzle in its own frame (PHYSICS.md §4): the interface
// behind which the analytic twin jet and an imported CFD grid are interchangeable. The
// nozzle bar (nozzle_bar.h) tiles one such field along the bar and places it in the world.
//
// The nozzle frame:
//
//        n = a x y
//        ^
//        |     . . . jet . . .
//        |  .                    air blows along +a
//        o ----------------------> a   (unit jet axis)
//       /   origin: the nozzle centre, midway between its two outlets
//      y    across the bar (the outlets sit on this axis)
//
// Local coordinates are the components along (a, y, n), in m; velocities likewise, in m/s.
// A field is immutable once built and its methods are const and free of shared mutable
// state, so many threads may query one field at once.
#pragma once

#include <Eigen/Core>

#include "engine/geometry/aabb.h"

namespace sorter::engine::fluid {

using geometry::Aabb;

class SingleNozzleField {
 public:
  virtual ~SingleNozzleField() = default;

  // p_local: a point in the nozzle frame (m). Returns false outside the field's coupling
  // region, where no fluid work is done and *u_local is left untouched; otherwise sets
  // *u_local (m/s, nozzle frame).
  virtual bool Velocity(const Eigen::Vector3d& p_local, Eigen::Vector3d* u_local) const = 0;

  // A box (nozzle frame, m) that contains the whole coupling region: Velocity() returns
  // false everywhere outside it.
  virtual Aabb LocalBounds() const = 0;

  // m/s, an upper bound of |u| anywhere in the field (the DEM world's runaway guard bounds
  // clump speeds by it, engine/dem/world/dem_world.h).
  virtual double MaxSpeed() const = 0;
};

}  // namespace sorter::engine::fluid
