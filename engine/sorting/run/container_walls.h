// The walls of the walled container model (container_model.h, container_capture.h): the
// reject and accept containers as open boxes of two-sided DEM plates, extruded across the
// containers' width in y (the nozzle bar's span).
//
//   reject box (x-z plane, sorter_geometry_2d.h): the opening P0..P1 stays open; plates
//     from P0 and from P1 along the inward normal, `depth` long (its lower and upper
//     walls, whose edges at the opening are the rims), and the back wall joining their
//     far ends;
//   accept box: the opening [accept_x -+ w/2] at z_acc stays open; two side walls from
//     z_acc down to z_acc - depth (their top edges are the rims) and the bottom.
//
// No end walls in y: the containers span the bar (0.16 m), wider than the belt (0.14 m),
// and a particle that drifts past an end is lost there as in the capture-plane model.
// Two-sided, because particles meet the walls from outside (a reject box hit from below,
// an accept rim) as well as from inside.
#pragma once

#include <string>

#include "engine/geometry/sorter_scene_geometry.h"
#include "engine/sorting/run/container_capture.h"

namespace sorter::engine::sorting {

inline constexpr int kContainerWallCount = 6;

// Appends the six plates with ids first_id .. first_id + 5 and the given wall material.
void AppendContainerWalls(const ContainerCaptureConfig& containers, const std::string& material, int first_id,
                          geometry::SceneWalls* walls);

}  // namespace sorter::engine::sorting
