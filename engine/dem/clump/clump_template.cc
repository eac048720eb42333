#include "engine/dem/clump/clump_template.h"

#include <cassert>
#include <cmath>

namespace sorter::engine {

std::string ValidateClumpTemplate(const ClumpTemplate& clump) {
  const std::string who = "clump template '" + clump.name + "': ";
  if (clump.name.empty()) return "clump template without a name";
  if (clump.offsets.size() != clump.radii.size()) {
    return who + "offsets and radii differ in length";
  }
  const int n = clump.sphere_count();
  if (n < kMinClumpSpheres || n > kMaxClumpSpheres) {
    return who + std::to_string(n) + " spheres, allowed " + std::to_string(kMinClumpSpheres) +
           ".." + std::to_string(kMaxClumpSpheres);
  }
  for (int i = 0; i < n; ++i) {
    const double r = clump.radii[i];
    if (!std::isfinite(r) || !(r > 0.0)) {
      return who + "sphere " + std::to_string(i) + " has radius " + std::to_string(r) +
             ", must be finite and > 0";
    }
    if (!clump.offsets[i].allFinite()) {
      return who + "sphere " + std::to_string(i) + " has a non-finite offset";
    }
  }
  return {};
}

void ClumpBounds(const ClumpTemplate& clump, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  assert(clump.sphere_count() > 0);
  *lo = clump.offsets[0].array() - clump.radii[0];
  *hi = clump.offsets[0].array() + clump.radii[0];
  for (int i = 1; i < clump.sphere_count(); ++i) {
    *lo = lo->cwiseMin((clump.offsets[i].array() - clump.radii[i]).matrix());
    *hi = hi->cwiseMax((clump.offsets[i].array() + clump.radii[i]).matrix());
  }
}

}  // namespace sorter::engine
