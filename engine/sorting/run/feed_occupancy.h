// The belt occupancy a feed implies, and the warning when it passes optical sorting's
// operating limit (issue 5: "a mass flow that stacks particles").
//
// A camera classifies and locates particles only while they lie apart on the belt. The
// expected covered fraction of the belt, if the feed spreads over the whole belt width and
// moves at belt speed, is
//
//   coverage = mass_flow / (belt_velocity * belt_width * sigma),
//   1 / sigma = sum_i f_i * mean_area_i / mean_mass_i,
//
// f_i the material's mass fraction, mean_mass_i and mean_area_i the means over its
// templates (the inlet draws templates with equal probability), the area being the
// largest projection (a particle at rest lies on its flattest side under the camera).
// Against the seed (PHYSICS.md §8: about 50 % measured at 500 g/s and 0.9 m/s) it gives
// 58 %: the particles' slower speed raises the real value, touching projections counted
// once and particles not lying flat lower it; tests/engine/stress checks 30 %.
//
// Limit: kOccupancyLimit = 0.5. Above half coverage, randomly placed particles mostly
// touch a neighbour (for a random sequential packing of discs, nearly every disc has a
// neighbour within one diameter above ~0.4 coverage), so the camera sees merged blobs;
// and the seed's by-catch is worst at its ~50 % occupancy point. At coverage >= 1 the feed
// cannot lie as a monolayer at all and must stack.
#pragma once

#include <string>
#include <vector>

#include "engine/sorting/run/sorting_config.h"
#include "engine/sorting/run/sorting_shapes.h"

namespace sorter::engine::sorting {

inline constexpr double kOccupancyLimit = 0.5;

// The expected coverage (see above); 0 without a feed.
double ExpectedFeedCoverage(const SortingRunConfig& config, const SortingShapes& shapes);

// One warning naming the coverage, the limit and the mass flow that would meet it, when
// the coverage passes kOccupancyLimit; none otherwise.
std::vector<std::string> FeedOccupancyWarnings(const SortingRunConfig& config, const SortingShapes& shapes);

}  // namespace sorter::engine::sorting
