#include "engine/sorting/run/container_walls.h"

namespace sorter::engine::sorting {
namespace {

// A two-sided plate over the x-z segment a..b, extruded over [y_min, y_max].
geometry::Plate SegmentPlate(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double y_min, double y_max,
                             const std::string& material, int id, const char* name) {
  geometry::WallProperties p;
  p.id = geometry::WallId{id};
  p.name = name;
  p.material = material;
  const Eigen::Vector2d mid = 0.5 * (a + b), d = b - a;
  return geometry::MakePlate(Eigen::Vector3d(mid.x(), 0.5 * (y_min + y_max), mid.y()),
                             Eigen::Vector3d(d.x(), 0.0, d.y()), Eigen::Vector3d::UnitY(), 0.5 * d.norm(),
                             0.5 * (y_max - y_min), geometry::PlateSides::kTwoSided, p);
}

}  // namespace

void AppendContainerWalls(const ContainerCaptureConfig& c, const std::string& material, int first_id,
                          geometry::SceneWalls* walls) {
  const OpeningLine o = RejectOpening(c.reject);
  const Eigen::Vector2d p0 = o.p0, p1 = o.p0 + o.length * o.along;
  const Eigen::Vector2d back0 = p0 + c.reject.depth * o.inward, back1 = p1 + c.reject.depth * o.inward;
  const double h = 0.5 * c.accept.opening_width, top = c.accept.z, bottom = c.accept.z - c.accept.depth;
  const Eigen::Vector2d acc_lo_top(c.accept_x - h, top), acc_hi_top(c.accept_x + h, top);
  const Eigen::Vector2d acc_lo_bottom(c.accept_x - h, bottom), acc_hi_bottom(c.accept_x + h, bottom);
  auto add = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, int k, const char* name) {
    walls->plates.push_back(SegmentPlate(a, b, c.y_min, c.y_max, material, first_id + k, name));
  };
  add(p0, back0, 0, "reject_lower_wall");
  add(p1, back1, 1, "reject_upper_wall");
  add(back0, back1, 2, "reject_back_wall");
  add(acc_lo_top, acc_lo_bottom, 3, "accept_upstream_wall");
  add(acc_hi_top, acc_hi_bottom, 4, "accept_downstream_wall");
  add(acc_lo_bottom, acc_hi_bottom, 5, "accept_bottom");
}

}  // namespace sorter::engine::sorting
