#include "engine/dem/scene/scene_shapes.h"

#include "engine/dem/clump/mass_properties.h"
#include "engine/dem/transport/builtin_clump_libraries.h"

namespace sorter::engine::dem {

std::string ResolveLibraryTemplate(const std::string& reference, ClumpTemplate* out, double* library_density) {
  const size_t colon = reference.find(':');
  if (colon == std::string::npos) {
    return "must be \"<library>:<template>\", e.g. \"brick:brick_c0_s0\", got \"" + reference + "\"";
  }
  ClumpLibrary library;
  if (std::string e = LoadBuiltinClumpLibrary(reference.substr(0, colon), &library); !e.empty()) return e;
  const std::string name = reference.substr(colon + 1);
  for (const ClumpTemplate& t : library.templates) {
    if (t.name == name) {
      *out = t;
      *library_density = library.density;
      return "";
    }
  }
  return "unknown template '" + name + "' in built-in clump library '" + reference.substr(0, colon) + "' (" +
         std::to_string(library.templates.size()) + " templates, e.g. '" +
         (library.templates.empty() ? std::string() : library.templates.front().name) + "')";
}

ClumpShape MakeClumpShape(const ClumpTemplate& spheres, double density, int material,
                          Eigen::Quaterniond* body_to_given) {
  if (spheres.sphere_count() == 1) {
    // Exact: no sampling error for the validation cases (drop test, incline).
    ClumpShape s = SingleSphere(spheres.radii[0], density, material);
    s.name = spheres.name;
    *body_to_given = Eigen::Quaterniond::Identity();
    return s;
  }
  const MassProperties props = ComputeMassProperties(spheres, density, DefaultMassPropertiesConfig());
  const ClumpTemplate principal = ToPrincipalFrame(spheres, props);
  ClumpShape s;
  s.name = spheres.name;
  s.offsets = principal.offsets;
  s.radii = principal.radii;
  s.mass = props.mass;
  s.principal_moments = props.principal_moments;
  s.material = material;
  // given = axes * body + centre (mass_properties.h), so axes rotates body into given.
  *body_to_given = Eigen::Quaterniond(props.principal_axes).normalized();
  return s;
}

}  // namespace sorter::engine::dem
