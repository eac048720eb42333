#include "engine/adjust/seed_materials.h"

namespace sorter::engine {

std::vector<MaterialSpec> SeedMaterials() {
  MaterialSpec brick;
  brick.name = "brick";
  brick.density = 2541.0;
  brick.reject = false;
  brick.mass_min = 1.2e-5;
  brick.mass_max = 8e-4;
  brick.projection_area_min = 1.45e-5;
  brick.projection_area_max = 8.6e-5;

  MaterialSpec sand_lime;
  sand_lime.name = "sand_lime_brick";
  sand_lime.density = 2565.0;
  sand_lime.reject = true;
  sand_lime.mass_min = 1.45e-5;
  sand_lime.mass_max = 5.4e-4;
  sand_lime.projection_area_min = 1.7e-5;
  sand_lime.projection_area_max = 5e-5;
  return {brick, sand_lime};
}

}  // namespace sorter::engine
