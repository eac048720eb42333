#include "engine/sorting/run/sorting_shapes.h"

#include <algorithm>

#include "engine/dem/transport/clump_shapes.h"

namespace sorter::engine::sorting {
namespace {

ShapeDataConfig DragShapeDataConfig() {
  ShapeDataConfig c = DefaultShapeDataConfig();
  c.direction_subdivisions = 2;
  c.projection_pixels = 48;
  c.projection_replicas = 2;
  c.surface_points_per_sphere = 600;
  c.surface_replicas = 2;
  return c;
}

}  // namespace

SortingShapes BuildSortingShapes(const SortingRunConfig& config) {
  SortingShapes s;
  for (const SortingMaterial& m : config.materials) {
    if (std::find(s.codes.begin(), s.codes.end(), m.pair_code) == s.codes.end()) s.codes.push_back(m.pair_code);
  }
  s.codes.push_back(kSortingBeltCode);
  s.codes.push_back(kSortingWallCode);
  const ShapeDataConfig drag_config = DragShapeDataConfig();
  for (size_t mi = 0; mi < config.materials.size(); ++mi) {
    const SortingMaterial& m = config.materials[mi];
    const int code = static_cast<int>(std::find(s.codes.begin(), s.codes.end(), m.pair_code) - s.codes.begin());
    dem::FeedComponent component;
    component.mass_fraction = m.mass_fraction;
    std::vector<int> of_material;
    for (const ClumpTemplate& t : m.library.templates) {
      const int index = static_cast<int>(s.shapes.size());
      component.shapes.push_back(index);
      of_material.push_back(index);
      s.shapes.push_back(dem::ShapeFromTemplate(t, m.library.density, code));
      const dem::ClumpShape& shape = s.shapes.back();
      s.material_of_shape.push_back(static_cast<int>(mi));
      s.mass_of_shape.push_back(shape.mass);
      ClumpTemplate body{t.name, t.material, shape.offsets, shape.radii};
      s.drag.push_back(ShapeData::Compute(body, shape.mass / m.library.density, 0.0, drag_config));
    }
    s.components.push_back(std::move(component));
    s.shapes_of_material.push_back(std::move(of_material));
  }
  return s;
}

}  // namespace sorter::engine::sorting
