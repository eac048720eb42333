// A clump template: the rigid shape of one particle type as a union of 1..20 spheres
// (PHYSICS.md §2). Templates are immutable model data (STYLE.md 4): simulated spheres refer
// to a template by ClumpTemplateIndex and an offset into its arrays instead of storing their
// own radius and body-frame offset (STYLE.md 5), which is why offsets and radii are two
// parallel arrays rather than an array of sphere structs.
//
// Spheres of one clump never interact with each other, so they may overlap freely; every
// derived quantity (volume, inertia, surface, projection) counts an overlap once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace sorter::engine {

// Index of a template in the model's template table; its own type so that it cannot be
// mixed up with a particle or sphere index.
struct ClumpTemplateIndex {
  std::int32_t value = -1;
  friend bool operator==(ClumpTemplateIndex, ClumpTemplateIndex) = default;
};

inline constexpr int kMinClumpSpheres = 1;
inline constexpr int kMaxClumpSpheres = 20;

struct ClumpTemplate {
  std::string name;                      // unique within a library; names it in errors
  std::string material;                  // material name, e.g. "brick", "sand_lime_brick"
  std::vector<Eigen::Vector3d> offsets;  // m, sphere centres in the body frame
  std::vector<double> radii;             // m, one per offset, > 0

  int sphere_count() const { return static_cast<int>(radii.size()); }
};

// Empty when `clump` is usable; otherwise one message that names the template and the
// first problem found (sphere count outside 1..20, mismatched arrays, a radius that is not
// finite and > 0, an offset that is not finite).
std::string ValidateClumpTemplate(const ClumpTemplate& clump);

// Axis-aligned bounds of the union of spheres, m. REQUIRES: at least one sphere.
void ClumpBounds(const ClumpTemplate& clump, Eigen::Vector3d* lo, Eigen::Vector3d* hi);

}  // namespace sorter::engine
