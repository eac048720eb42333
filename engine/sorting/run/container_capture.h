// The containers' fate rules (PHYSICS.md §1, §5 "Fates"). A particle's fate is decided by
// the path of its centre of mass between two steps, in the x-z plane, under one of two
// container models (container_model.h; SortingRunConfig::containers):
//
// Capture planes (default):
//  - reject: the path crosses the reject opening (segment P0..P1 of the adjustment model,
//    sorter_geometry_2d.h) from outside to inside, with y across the container's width;
//  - accept: the path crosses the accept opening's plane z = z_acc downward inside
//    [accept_x - w/2, accept_x + w/2] (and the container's width in y);
//  - lost: it enters the reject container's box other than through the opening (it hit
//    the container from outside), or it leaves the domain (fell past both, off the belt's
//    sides, or off the chute).
//
// Why openings and not walls by default: a particle that has crossed an opening stays in
// its container in the seed's sense, and catching it there removes it from the DEM instead
// of piling it up in a box. The price is that a particle grazing the outside of the reject
// container is "lost" rather than deflected into the accept container; the fates table
// tells how often that happens (reason "reject_wall").
//
// Walled (option): both containers are boxes of DEM plates (container_walls.h), so a
// particle can rebound off a rim or a wall, into its box, out of it, or into the other
// one. The fate is where the particle ends up, taken at a capture plane half a box deep:
//  - reject: the path crosses, inward, the plane parallel to the opening at depth/2 behind
//    it, between the box's side walls (0 <= along <= l_c) and across its width in y;
//  - accept: the path crosses z = z_acc - depth/2 downward between the box's side walls;
//  - lost: it leaves the domain (the walls keep it from entering a box any other way).
// Half a box deep, a centre is past the rims and inside the walls: it can leave again
// only by a rebound straight back out through the opening, which we neglect, and catching
// it there (rather than after it has settled) needs no per-particle state, so checkpoints
// and the error budget's recheck flights work unchanged. The walls are built with the DEM
// world, so the walled model needs an explicit arrangement (the adaptive one moves the
// containers after the warm-up; ValidateSortingRun refuses the pair).
#pragma once

#include <Eigen/Core>

#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/sorting/rates/particle_fate.h"
#include "engine/sorting/run/container_model.h"

namespace sorter::engine::sorting {

enum class Capture { kNone, kReject, kAccept, kRejectWall };

// The fate a capture decides (hitting the reject box from outside is lost); false for kNone.
bool FateOfCapture(Capture capture, Fate* fate);

struct ContainerCaptureConfig {
  RejectContainerPlacement reject;
  AcceptContainerPlacement accept;
  double accept_x = 0.0;       // m, centre of the accept opening
  double y_min = 0.0, y_max = 0.14;  // m, the containers' width across the belt
  ContainerModel model = ContainerModel::kCapturePlanes;
};

class ContainerCapture {
 public:
  explicit ContainerCapture(const ContainerCaptureConfig& config);

  // Fate of a centre that moved from `from` to `to` during one step.
  Capture Classify(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  const Quad& reject_quad() const { return reject_quad_; }
  const OpeningLine& reject_opening() const { return opening_; }
  double accept_z() const { return config_.accept.z; }
  // Lowest and furthest points the containers reach (for the domain box).
  double lowest_z() const;
  double furthest_x() const;

 const ContainerCaptureConfig& config() const { return config_; }

 private:
  Capture ClassifyCapturePlanes(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  Capture ClassifyWalled(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  ContainerCaptureConfig config_;
  OpeningLine opening_;
  Quad reject_quad_;
};

}  // namespace sorter::engine::sorting
