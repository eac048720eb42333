// A box built from six one-sided plates (five when the top is open: a container is "an
// open box", PHYSICS.md §1). Plates, not a mesh, because a plate's contact is one
// closest-point test and its rims are exact.
//
// Which side is free: a container holds particles inside, so its plates face inward; an
// obstacle keeps them outside, so its plates face outward. Each plate is one-sided with
// its normal toward the free side (see plate.h), so a particle that sinks in slightly is
// pushed back to the side it came from.
//
// Box frame: the box's local axes are the columns of `orientation`; "top" is local +z.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "engine/geometry/plate.h"

namespace sorter::engine::geometry {

enum class BoxFreeSide { kInside, kOutside };

struct BoxSpec {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();                     // m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();      // local -> world
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();               // m, each > 0
  bool open_top = false;                     // omit the local +z face (container opening)
  BoxFreeSide free_side = BoxFreeSide::kInside;
  // Copied to every plate; plate k gets id first_id + k and name "<name>/<face>", with
  // faces in the order bottom, +x, -x, +y, -y, top.
  WallProperties properties;
};

// Appends the plates to *out. REQUIRES: half_extents > 0 and a unit quaternion
// (asserted: boxes are built by engine code from validated configs).
void AppendBoxPlates(const BoxSpec& spec, std::vector<Plate>* out);

}  // namespace sorter::engine::geometry
