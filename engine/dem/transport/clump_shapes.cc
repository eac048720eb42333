#include "engine/dem/transport/clump_shapes.h"

#include <algorithm>

#include "engine/dem/clump/mass_properties.h"

namespace sorter::engine::dem {

ClumpShape ShapeFromTemplate(const ClumpTemplate& clump, double density, int material,
                             Eigen::Quaterniond* body_to_given) {
  if (clump.sphere_count() == 1) {
    ClumpShape s = SingleSphere(clump.radii[0], density, material);
    s.name = clump.name;
    if (body_to_given) *body_to_given = Eigen::Quaterniond::Identity();
    return s;
  }
  const MassProperties props = ComputeMassProperties(clump, density, DefaultMassPropertiesConfig());
  const ClumpTemplate principal = ToPrincipalFrame(clump, props);
  ClumpShape s;
  s.name = clump.name;
  s.offsets = principal.offsets;
  s.radii = principal.radii;
  s.mass = props.mass;
  s.principal_moments = props.principal_moments;
  s.material = material;
  // given = axes * body + centre (mass_properties.h), so the axes rotate body into given.
  if (body_to_given) *body_to_given = Eigen::Quaterniond(props.principal_axes).normalized();
  return s;
}

double BoundingRadius(const ClumpShape& shape) {
  double r = 0.0;
  for (size_t k = 0; k < shape.radii.size(); ++k) r = std::max(r, shape.offsets[k].norm() + shape.radii[k]);
  return r;
}

}  // namespace sorter::engine::dem
