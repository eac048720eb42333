#include "engine/dem/calibration/lifted_cylinder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/dem/clump/clump_template.h"

namespace sorter::engine::dem {
namespace {
constexpr double kSpacing = 2.02;    // centre distance in sphere radii
constexpr double kFloorGap = 0.1;    // bottom sphere's gap above the floor in sphere radii
}  // namespace

ClumpShape ColumnShape(int spheres, double radius, double density, int material) {
  ClumpShape s;
  s.name = "cylinder_column";
  const double spacing = kSpacing * radius;
  const double sphere_mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  double axial = 0.0;  // sum m z^2 about the centre of mass
  for (int k = 0; k < spheres; ++k) {
    const double z = (k - 0.5 * (spheres - 1)) * spacing;
    s.offsets.emplace_back(0.0, 0.0, z);
    s.radii.push_back(radius);
    axial += sphere_mass * z * z;
  }
  s.mass = sphere_mass * spheres;
  const double own = 0.4 * sphere_mass * radius * radius * spheres;
  s.principal_moments = Eigen::Vector3d(own + axial, own + axial, own);
  s.material = material;
  return s;
}

CylinderLayout LayOutCylinder(const CylinderOfSpheres& c) {
  CylinderLayout out;
  const double r = c.sphere_radius;
  const double spacing = kSpacing * r;
  const int per_height = std::max(1, static_cast<int>(std::ceil(c.height / spacing)));
  const int stacks = (per_height + kMaxClumpSpheres - 1) / kMaxClumpSpheres;
  out.spheres_per_column = (per_height + stacks - 1) / stacks;
  const double column_length = out.spheres_per_column * spacing;
  const double ring = c.inner_radius + r;
  // Whole columns around the ring, each arc at least `spacing`: the chord between
  // neighbours stays above 2 r_w (no two columns touch) for any ring of 6 or more.
  const int around = std::max(6, static_cast<int>(std::floor(2.0 * std::numbers::pi * ring / spacing)));
  out.column_gap = 2.0 * ring * std::sin(std::numbers::pi / around) - 2.0 * r;
  for (int k = 0; k < around; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / around;
    for (int s = 0; s < stacks; ++s) {
      const double z = c.floor_z + kFloorGap * r + r + s * column_length + 0.5 * (out.spheres_per_column - 1) * spacing;
      out.centres.emplace_back(c.axis_xy.x() + ring * std::cos(phi), c.axis_xy.y() + ring * std::sin(phi), z);
    }
  }
  return out;
}

CylinderLift::CylinderLift(uint32_t first_id, std::vector<Eigen::Vector3d> rest_centres, double lift_start,
                           double lift_speed)
    : first_id_(first_id), rest_(std::move(rest_centres)), lift_start_(lift_start), lift_speed_(lift_speed) {}

double CylinderLift::Lift(double time) const { return lift_speed_ * std::max(0.0, time - lift_start_); }

void CylinderLift::Apply(double time, double dt, DemState* state) {
  // The state is at time + dt once this step is done.
  const double t = time + dt;
  const Eigen::Vector3d velocity(0.0, 0.0, t > lift_start_ ? lift_speed_ : 0.0);
  const Eigen::Vector3d rise(0.0, 0.0, Lift(t));
  for (size_t c = 0; c < state->size(); ++c) {
    const uint32_t k = state->id[c] - first_id_;  // wraps for ids below first_id_
    if (k >= rest_.size()) continue;
    state->position[c] = rest_[k] + rise;
    state->velocity[c] = velocity;
    state->orientation[c] = Eigen::Quaterniond::Identity();
    state->body_rate[c].setZero();
  }
}

}  // namespace sorter::engine::dem
