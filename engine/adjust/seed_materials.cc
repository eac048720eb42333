#include "engine/adjust/seed_materials.h"

#include "engine/core/seed_tab3.h"

namespace sorter::engine {

namespace {

MaterialSpec FromTab3(const seed::Tab3Material& t, bool reject) {
  MaterialSpec m;
  m.name = t.name;
  m.density = t.density;
  m.reject = reject;
  m.mass_min = t.mass_min;
  m.mass_max = t.mass_max;
  m.projection_area_min = t.area_min;
  m.projection_area_max = t.area_max;
  return m;
}

}  // namespace

std::vector<MaterialSpec> SeedMaterials() {
  // Seed §6.2: sand-lime brick is the reject fraction.
  return {FromTab3(seed::kBrick, false), FromTab3(seed::kSandLimeBrick, true)};
}

}  // namespace sorter::engine
