// The immutable part of a DEM scene (STYLE.md 4, MuJoCo's mjModel): clump shapes,
// materials and their pair coefficients, walls, gravity, the step. Built and validated
// once; a DemWorld holds it by const reference and only the state changes per step.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/dem/contact/contact_law.h"
#include "engine/dem/contact/contact_model_registry.h"
#include "engine/dem/contact/material_pairs.h"
#include "engine/geometry/aabb.h"
#include "engine/geometry/sorter_scene_geometry.h"

namespace sorter::engine::dem {

// A clump as the world needs it: spheres in the body frame, which is the principal frame
// centred at the centre of mass.
struct ClumpShape {
  std::string name;
  std::vector<Eigen::Vector3d> offsets;  // m, sphere centres, body frame
  std::vector<double> radii;             // m
  double mass = 0.0;                     // kg
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // kg m^2
  int material = 0;                      // index into DemModelConfig::materials
};

// One sphere of radius r and density rho as a clump.
ClumpShape SingleSphere(double radius, double density, int material);

// A material's elastic constants, for the Hertz-Mindlin contact (normal_hertz.h).
struct MaterialElasticity {
  std::string material;        // code, as in DemModelConfig::materials
  double young_modulus = 0.0;  // Pa, E > 0
  double poisson_ratio = 0.25; // [-], [0, 0.5)
};

struct DemModelConfig {
  // Material codes of particles and walls, e.g. "SB", "B", "CB", "SW" (seed Tab. 1). Walls
  // name theirs in WallProperties::material.
  std::vector<std::string> materials;
  std::vector<ClumpShape> shapes;
  geometry::SceneWalls walls;
  MaterialPairTable pairs;                  // COR, sliding and rolling friction per pair
  ContactModelNames contact_models;
  double contact_time = 5e-4;               // s, t_c of every pair (seed §3.3)
  double poisson_ratio = 0.25;              // for k_t (PHYSICS.md §3, our choice)
  // Hertz-Mindlin only: every material's E (and nu = poisson_ratio) unless listed in
  // `elasticity`. The default, 5e7 Pa, is a reduced modulus as DEM practice uses (real
  // brick is ~1e10 Pa and would need a ~30x smaller step): at 3 m/s it gives the seed's
  // particles contacts of roughly the linear law's 5e-4 s.
  double young_modulus = 5e7;
  std::vector<MaterialElasticity> elasticity;
  // m/s, Hertz-Mindlin only: a Hertz contact is shorter the faster the impact
  // (t_c ~ v^-1/5), so the step is checked against the shortest contact of any two shapes
  // (and any shape and wall) at this impact speed. 3 m/s: a particle thrown off a 2.9 m/s
  // belt.
  double hertz_check_speed = 3.0;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81}; // m/s^2
  double time_step = 1e-5;                  // s (seed: 50 steps per contact)
  double min_steps_per_contact = 20.0;      // t_c / dt must reach this
  double skin = 0.5e-3;                     // m, Verlet skin
  // Clumps whose centre leaves this box are removed as lost. Empty = never.
  geometry::Aabb domain;
  // m/s, run-time runaway guard (DemWorld::Step): a clump faster than this (centre speed,
  // or spin times its reach) stops the run with kNumerical. 0 = derive it from the scene
  // (dem_world.h, "Run-time guards"); > 0 overrides. Legitimate motion never comes near
  // the derived bound; a contact integrated with too large a step runs away exponentially.
  double max_speed = 0.0;
};

class DemModel {
 public:
  // InvalidConfig naming the field or pair; kNumerical (with the safe step) for a step
  // too large for the contact time.
  static EngineError Build(DemModelConfig config, DemModel* out);

  const DemModelConfig& config() const { return config_; }
  const ContactLaw& law() const { return law_; }
  int material_count() const { return static_cast<int>(config_.materials.size()); }
  const PairCoefficients& Pair(int a, int b) const { return pairs_[a * material_count() + b]; }
  int WallMaterial(int wall_id) const { return wall_material_[wall_id]; }
  // Smallest principal moment of each shape: the conservative scalar inertia the
  // rolling sub-models need (contact_geometry.h).
  double SmallestMoment(int shape) const { return smallest_moment_[shape]; }
  double LargestRadius() const { return largest_radius_; }

 private:
  DemModelConfig config_;
  ContactLaw law_;
  std::vector<PairCoefficients> pairs_;
  std::vector<int> wall_material_;  // by wall id
  std::vector<double> smallest_moment_;
  double largest_radius_ = 0.0;
};

int MaterialIndex(const DemModelConfig& config, const std::string& code);

}  // namespace sorter::engine::dem
