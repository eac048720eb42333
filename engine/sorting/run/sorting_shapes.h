// The shapes a sorting run simulates, with what each one needs beyond the DEM: its
// material and class, its mass, and the drag data (sphericity, volume-equivalent
// diameter, A_perp and phi_perp on a direction table; PHYSICS.md §2, §4).
//
// The drag data are computed on the principal-frame spheres (the DEM body frame), so a
// direction in the body frame looks up A_perp directly. The direction table and the
// rasterisation are coarser than the clump library's defaults (2 replicas of 48 pixels on
// 162 directions): drag needs A_perp to a few per cent, and the run computes it for every
// template at start-up.
#pragma once

#include <vector>

#include "engine/dem/clump/shape_data.h"
#include "engine/dem/transport/feed_inlet.h"
#include "engine/dem/world/dem_model.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting {

struct SortingShapes {
  std::vector<std::string> codes;          // DemModelConfig::materials: feed codes, belt, wall
  std::vector<dem::ClumpShape> shapes;     // by shape index
  std::vector<int> material_of_shape;      // SortingRunConfig::materials index
  std::vector<double> mass_of_shape;       // kg
  std::vector<ShapeData> drag;             // by shape, body frame
  std::vector<std::vector<int>> shapes_of_material;  // template order
  std::vector<dem::FeedComponent> components;        // one per material
};

inline constexpr const char* kSortingBeltCode = "CB";
inline constexpr const char* kSortingWallCode = "SW";

SortingShapes BuildSortingShapes(const SortingRunConfig& config);

}  // namespace sorter::engine::sorting
