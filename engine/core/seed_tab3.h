// The seed study's material data (seed §3.2 and Tab. 3) in one place: densities and the
// ranges of particle mass and projection area of brick and sand-lime brick.
#pragma once

namespace sorter::engine::seed {

struct Tab3Material {
  const char* name;
  double density;                 // kg/m^3
  double mass_min, mass_max;      // kg
  double area_min, area_max;      // m^2, projection area
};

inline constexpr Tab3Material kBrick{"brick", 2541.0, 1.2e-5, 8e-4, 1.45e-5, 8.6e-5};
inline constexpr Tab3Material kSandLimeBrick{"sand_lime_brick", 2565.0, 1.45e-5, 5.4e-4, 1.7e-5, 5e-5};

}  // namespace sorter::engine::seed
