#include "engine/geometry/box.h"

#include <cassert>
#include <cmath>
#include <string>

namespace sorter::engine::geometry {

void AppendBoxPlates(const BoxSpec& spec, std::vector<Plate>* out) {
  assert((spec.half_extents.array() > 0.0).all());
  assert(std::abs(spec.orientation.norm() - 1.0) < 1e-9);
  const Eigen::Matrix3d r = spec.orientation.toRotationMatrix();
  const Eigen::Vector3d& h = spec.half_extents;
  struct Face {
    const char* name;
    int axis;     // local axis of the outward face normal
    double sign;  // +1 or -1
  };
  static constexpr Face kFaces[6] = {{"bottom", 2, -1.0}, {"+x", 0, 1.0}, {"-x", 0, -1.0},
                                     {"+y", 1, 1.0},      {"-y", 1, -1.0}, {"top", 2, 1.0}};
  const double facing = spec.free_side == BoxFreeSide::kInside ? -1.0 : 1.0;
  std::int32_t k = 0;
  for (const Face& f : kFaces) {
    const std::int32_t index = k++;
    if (spec.open_top && f.axis == 2 && f.sign > 0.0) continue;
    const int a = (f.axis + 1) % 3, b = (f.axis + 2) % 3;
    const Eigen::Vector3d outward = f.sign * r.col(f.axis);
    const Eigen::Vector3d normal = facing * outward;
    // Pick (u, v) so that u x v = normal: (e_a, e_b) is right-handed about e_axis.
    const Eigen::Vector3d u = r.col(a);
    const Eigen::Vector3d v = normal.dot(r.col(f.axis)) > 0.0 ? Eigen::Vector3d(r.col(b)) : Eigen::Vector3d(-r.col(b));
    WallProperties props = spec.properties;
    props.id.value = spec.properties.id.value + index;
    props.name = spec.properties.name + "/" + f.name;
    out->push_back(MakePlate(spec.centre + h[f.axis] * outward, u, v, h[a], h[b], PlateSides::kOneSided,
                             std::move(props)));
  }
}

}  // namespace sorter::engine::geometry
