// The static angle of repose (seed Appendix A.1): an open cylinder standing on a floor is
// filled with the material and pulled up slowly; the material runs out and forms a pile
// whose angle depends mainly on particle-particle sliding and rolling friction.
//
// Procedure of one run (each run its own DemWorld, repeated over `seeds` for the spread):
//  1. fill: the lattice of calibration_particles.h inside the cylinder, fill_mass of
//     clumps (rounded to whole clumps); the cylinder is as tall as that lattice needs.
//  2. settle for settle_time with the cylinder at rest.
//  3. lift at lift_speed until the cylinder's lower rim is above every particle, then
//     take the cylinder away (lifted_cylinder.h: a ring of prescribed-motion columns).
//  4. rest for rest_time; then fit the pile (surface_fit.h: FitPile) with bins of
//     profile_bin_diameters particle diameters (a diameter = 2 bounding radii), the foot
//     where the profile drops below foot_height_diameters diameters, the window
//     [fit_inner_fraction, 1] of the foot radius. Half a diameter by default: a pile of a
//     few hundred clumps is only ~10 diameters across, and whole-diameter bins would leave
//     3 or 4 points on its flank.
// Particles that roll off the floor leave the domain and are counted, not fitted.
//
// Walls: the floor is a plate of floor_material; the cylinder's columns are clumps of
// cylinder_material. The pair table must hold (particle, floor) and (particle, cylinder);
// the pairs (cylinder, cylinder) and (cylinder, floor) that the model asks for but that
// never touch (the columns stand apart and above the floor) are added as copies when
// missing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/calibration/calibration_particles.h"
#include "engine/dem/calibration/surface_fit.h"
#include "engine/dem/transport/dem_settings.h"

namespace sorter::engine::dem {

struct StaticReposeConfig {
  CalibrationParticles particles;
  DemSettings dem;
  std::string floor_material = "SW";     // pair code of the floor. Default "SW" (our choice)
  std::string cylinder_material = "SW";  // pair code of the cylinder. Default "SW"
  double cylinder_radius = 0.03;         // m, inner, in (0, 1]. Default 0.03
  double cylinder_sphere_radius = 2.5e-3;  // m, r_w of the columns, in [0.2e-3, cylinder_radius / 2]
  double fill_mass = 0.1;                // kg, > 0. Default 0.1
  double settle_time = 0.3;              // s, >= 0. Default 0.3
  double lift_speed = 0.05;              // m/s, in (0, 1]. Default 0.05 ("slowly", seed A.1)
  double rest_time = 1.0;                // s after the cylinder has gone, > 0. Default 1.0
  double floor_half_size = 0.25;         // m, half the floor's side, > 2 cylinder radii. Default 0.25
  double profile_bin_diameters = 0.5;    // profile bin width in particle diameters, in (0, 4]. Default 0.5
  double foot_height_diameters = 1.5;    // in particle diameters, > 0. Default 1.5
  double fit_inner_fraction = 0.25;      // of the foot radius, in [0, 1). Default 0.25
  double gravity = 9.81;                 // m/s^2, > 0
  std::vector<uint64_t> seeds{1, 2, 3};  // one run each, >= 1 seed
  int threads = 1;
};

struct StaticReposeRun {
  uint64_t seed = 0;
  double angle_deg = 0.0;     // pile angle from the fit
  double foot_radius = 0.0;   // m
  int fit_points = 0;         // profile bins in the fit window
  std::vector<ProfilePoint> profile;  // the pile's upper profile over the radius, heights above the floor
  long long clumps = 0;       // filled
  long long lost = 0;         // rolled off the floor
  double lift_end_time = 0.0; // s, when the cylinder was taken away
  double simulated_time = 0.0;
  long long sphere_steps = 0;
  double wall_time_seconds = 0.0;
};

struct StaticReposeResult {
  std::vector<StaticReposeRun> runs;
  double mean_angle_deg = 0.0;
  double std_angle_deg = 0.0;  // sample standard deviation over runs (0 for one run)
};

// InvalidConfig naming the field; kNumerical for a step too large for the contact time
// or a diverging run; kCancelled when the observer says stop.
EngineError ValidateStaticRepose(const StaticReposeConfig& config);
EngineError RunStaticRepose(const StaticReposeConfig& config, RunObserver& observer, StaticReposeResult* out);

}  // namespace sorter::engine::dem
