// What the stress cases share: a one-material sphere model, plates, and a stepping loop
// that checks stability every step (no NaN, nothing through a wall, bounded speed).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"

namespace sorter::engine::dem::stress {

constexpr double kRadius = 2.25e-3;  // m, a 4.5 mm sphere (the seed's sieve range)
constexpr double kDensity = 2541.0;  // kg/m^3, brick
constexpr double kG = 9.81;          // m/s^2

// Particles "P" and walls "W" with one pair set for both.
inline DemModelConfig SphereConfig(double e, double mu, double mu_r, double dt) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, kDensity, 0)};
  c.pairs.Set("P", "P", {e, mu, mu_r});
  c.pairs.Set("P", "W", {e, mu, mu_r});
  c.time_step = dt;
  return c;
}

// A plate with normal u x v through `centre`.
inline geometry::Plate MakeWall(int id, const Eigen::Vector3d& centre, const Eigen::Vector3d& u,
                                const Eigen::Vector3d& v, double half_u, double half_v, geometry::PlateSides sides,
                                const Eigen::Vector3d& surface_velocity = Eigen::Vector3d::Zero()) {
  geometry::WallProperties props;
  props.id = geometry::WallId{id};
  props.name = "wall" + std::to_string(id);
  props.material = "W";
  props.surface_velocity = surface_velocity;
  return geometry::MakePlate(centre, u, v, half_u, half_v, sides, props);
}

// The horizontal floor z = 0, normal +z.
inline geometry::Plate HorizontalFloor(double half, const Eigen::Vector3d& surface_velocity = Eigen::Vector3d::Zero()) {
  return MakeWall(0, Eigen::Vector3d::Zero(), {1, 0, 0}, {0, 1, 0}, half, half, geometry::PlateSides::kOneSided,
                  surface_velocity);
}

inline EngineError AddSphere(DemWorld* world, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                             const Eigen::Vector3d& w = Eigen::Vector3d::Zero()) {
  return world->AddClump(0, x, v, Eigen::Quaterniond::Identity(), w);
}

// Steps n times; after each step checks that the state is finite and `inside` holds for
// every clump (nothing through a wall), and tracks the largest speed. Stops at the first
// failure (a gtest failure names the step and clump). `each` runs after every step.
struct StabilityLog {
  double max_speed = 0.0;  // m/s
  long long steps = 0;
};
inline bool StepChecked(DemWorld* world, long long n, StabilityLog* log,
                        const std::function<bool(const Eigen::Vector3d&)>& inside,
                        const std::function<void()>& each = nullptr) {
  for (long long k = 0; k < n; ++k) {
    const EngineError e = world->Step();
    if (!e.ok()) {
      ADD_FAILURE() << "step " << log->steps << ": " << e.message;
      return false;
    }
    ++log->steps;
    const DemState& s = world->state();
    for (size_t c = 0; c < s.size(); ++c) {
      if (!s.position[c].allFinite() || !s.velocity[c].allFinite() || !s.body_rate[c].allFinite()) {
        ADD_FAILURE() << "step " << log->steps << ": clump " << s.id[c] << " is not finite";
        return false;
      }
      if (!inside(s.position[c])) {
        ADD_FAILURE() << "step " << log->steps << ": clump " << s.id[c] << " at (" << s.position[c].transpose()
                      << ") is through a wall";
        return false;
      }
      log->max_speed = std::max(log->max_speed, s.velocity[c].norm());
    }
    if (each) each();
  }
  return true;
}

}  // namespace sorter::engine::dem::stress
