// The containers as capture openings (PHYSICS.md §1, §5 "Fates"). A particle's fate is
// decided by the path of its centre of mass between two steps, in the x-z plane:
//
//  - reject: the path crosses the reject opening (segment P0..P1 of the adjustment model,
//    sorter_geometry_2d.h) from outside to inside, with y across the container's width;
//  - accept: the path crosses the accept opening's plane z = z_acc downward inside
//    [accept_x - w/2, accept_x + w/2] (and the container's width in y);
//  - lost: it enters the reject container's box other than through the opening (it hit
//    the container from outside), or it leaves the domain (fell past both, off the belt's
//    sides, or off the chute).
//
// Why openings and not walls: a particle that has crossed an opening stays in its
// container in the seed's sense, and catching it there removes it from the DEM instead of
// piling it up in a box. The price is that a particle grazing the outside of the reject
// container is "lost" rather than deflected into the accept container; the fates table
// tells how often that happens (reason "reject_wall").
#pragma once

#include <Eigen/Core>

#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/sorting/rates/particle_fate.h"

namespace sorter::engine::sorting {

enum class Capture { kNone, kReject, kAccept, kRejectWall };

// The fate a capture decides (hitting the reject box from outside is lost); false for kNone.
bool FateOfCapture(Capture capture, Fate* fate);

struct ContainerCaptureConfig {
  RejectContainerPlacement reject;
  AcceptContainerPlacement accept;
  double accept_x = 0.0;       // m, centre of the accept opening
  double y_min = 0.0, y_max = 0.14;  // m, the containers' width across the belt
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

 private:
  ContainerCaptureConfig config_;
  OpeningLine opening_;
  Quad reject_quad_;
};

}  // namespace sorter::engine::sorting
