// A plate: a finite oriented rectangle, the workhorse wall of the sorter (belt, side
// walls, chute, container walls).
//
//            v_axis
//              ^
//        +-----|-----+      normal = u_axis x v_axis (right-handed), points to the
//        |     |     |      free side: the side particles live on.
//        |     o-----|--> u_axis
//        |  centre   |  2 half_v
//        +-----------+
//           2 half_u
//
// Sides:
//  - kOneSided: solid behind the face (the belt, a container wall). A sphere whose centre
//    is behind the face but less than one radius deep is still pushed out along +normal,
//    so a particle that sinks in during one step is not pulled through; a centre deeper
//    than that is treated as on the far side and has no contact. Rims (edges) only touch
//    spheres whose centre is on the free side.
//  - kTwoSided: a thin sheet that can be touched from both sides (side walls); the
//    contact normal points toward whichever side the centre is on.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include "engine/geometry/aabb.h"
#include "engine/geometry/status.h"
#include "engine/geometry/wall.h"

namespace sorter::engine::geometry {

enum class PlateSides { kOneSided, kTwoSided };

struct Plate {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  // unit, in-plane
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();  // unit, in-plane, orthogonal to u_axis
  double half_u = 0.0;                                 // m, > 0, half-extent along u_axis
  double half_v = 0.0;                                 // m, > 0, half-extent along v_axis
  PlateSides sides = PlateSides::kOneSided;
  WallProperties properties;

  Eigen::Vector3d Normal() const { return u_axis.cross(v_axis); }
};

// A plate from a centre, two in-plane directions (normalised here; v is made orthogonal
// to u by Gram-Schmidt) and half-extents. The caller checks the result with ValidatePlate.
Plate MakePlate(const Eigen::Vector3d& centre, const Eigen::Vector3d& u_dir, const Eigen::Vector3d& v_dir,
                double half_u, double half_v, PlateSides sides, WallProperties properties);

// InvalidArgument naming the plate when its numbers are not finite, an axis is not unit
// length, the axes are not orthogonal (tolerance 1e-9) or a half-extent is not positive.
Status ValidatePlate(const Plate& p);

// The four corners, counterclockwise seen from the free side.
void PlateCorners(const Plate& p, Eigen::Vector3d corners[4]);

Aabb PlateAabb(const Plate& p);

}  // namespace sorter::engine::geometry
