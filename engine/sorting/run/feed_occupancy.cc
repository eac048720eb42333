#include "engine/sorting/run/feed_occupancy.h"

#include "engine/core/format.h"

namespace sorter::engine::sorting {

double ExpectedFeedCoverage(const SortingRunConfig& config, const SortingShapes& shapes) {
  if (!(config.mass_flow > 0.0)) return 0.0;
  double area_per_mass = 0.0;  // m^2/kg of the fed mixture
  for (size_t i = 0; i < config.materials.size() && i < shapes.shapes_of_material.size(); ++i) {
    const std::vector<int>& of = shapes.shapes_of_material[i];
    if (of.empty()) continue;
    double mass = 0.0, area = 0.0;
    for (int s : of) {
      mass += shapes.mass_of_shape[s];
      area += shapes.drag[s].projection_area_max();
    }
    area_per_mass += config.materials[i].mass_fraction * area / mass;
  }
  const double belt_area_rate = config.geometry.belt_velocity * config.geometry.belt_width;  // m^2/s
  return belt_area_rate > 0.0 ? config.mass_flow * area_per_mass / belt_area_rate : 0.0;
}

std::vector<std::string> FeedOccupancyWarnings(const SortingRunConfig& config, const SortingShapes& shapes) {
  const double coverage = ExpectedFeedCoverage(config, shapes);
  if (!(coverage > kOccupancyLimit)) return {};
  return {Format("feed: %.3g kg/s on a %.3g m belt at %.3g m/s covers %.0f %% of the belt even at belt speed, above "
                 "optical sorting's operating limit of %.0f %% (particles touch and %s in the camera's view); at most "
                 "%.3g kg/s keeps below it",
                 config.mass_flow, config.geometry.belt_width, config.geometry.belt_velocity, 100.0 * coverage,
                 100.0 * kOccupancyLimit, coverage >= 1.0 ? "stack" : "merge",
                 config.mass_flow * kOccupancyLimit / coverage)};
}

}  // namespace sorter::engine::sorting
