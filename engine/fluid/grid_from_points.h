// Scattered samples that lie on a rectilinear grid -> GridFieldData (grid_field.h). CFD
// exports list their points in solver order (cells, faces, a sampling set), not in grid
// order, and print coordinates with a few digits, so the grid lines are recovered by
// clustering: along each axis the sorted coordinates split into lines wherever a value is
// more than `tolerance` (m) above the first value of the current line, and a line sits at
// the mean of its members. The points fill the grid when every node gets exactly one point.
//
// A 2D cut plane (all points at one y, the across-the-bar coordinate) is extruded across
// the nozzle's slab: the plane's values are copied to y = -w/2 and y = +w/2 with w the slab
// width (the bar's pitch), so the field is uniform in y across the slab whatever y the
// plane was cut at. This is the 2D adjustment model's assumption (a jet homogeneous in y)
// carried into 3D. A plane normal to a or n cannot be extruded this way and is refused.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/fluid/grid_field.h"

namespace sorter::engine::fluid {

struct FieldSample {
  Eigen::Vector3d p;   // m, nozzle frame
  Eigen::Vector3d u;   // m/s, nozzle frame
  long long line = 0;  // where it came from, for error messages
};

struct GridFromPointsResult {
  GridFieldData data;
  bool extruded = false;  // the samples were a y = const plane
  double plane_y = 0.0;   // m, the plane's y when extruded
};

// InvalidConfig when the samples are empty, do not fill a rectilinear grid (the message
// says how many distinct coordinates each axis has and how many points that needs), two
// samples fall on one node (naming both lines), or they lie on a line or on a plane normal
// to a or n. REQUIRES: tolerance > 0, slab_width > 0.
EngineError GridFromPoints(const std::vector<FieldSample>& samples, double tolerance, double slab_width,
                           GridFromPointsResult* out);

}  // namespace sorter::engine::fluid
