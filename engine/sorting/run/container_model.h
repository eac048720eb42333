// How the sorting run models its reject and accept containers (container_capture.h says
// what each decides; container_walls.h builds the walls of the walled model).
#pragma once

namespace sorter::engine::sorting {

enum class ContainerModel {
  // Default: the containers are capture planes at their openings, not DEM walls.
  kCapturePlanes,
  // The containers are boxes of DEM plates (rims, side and back walls) that particles can
  // rebound off; a particle counts once its centre is half a box deep inside.
  kWalled,
};

const char* ContainerModelName(ContainerModel model);  // "capture_planes", "walled"

}  // namespace sorter::engine::sorting
