// The plate impact (seed Appendix A.3): a mass of material dropped onto a plate inclined at
// 45 deg, covered with the contact material of interest, bounces off it and is collected
// in three boxes side by side; the mass fractions in the boxes respond mainly to the
// coefficients of restitution (and to sliding friction, as particles also slide).
//
//   side view (x-z), y across:
//        [block]            drop: a block of clumps at rest, its bottom drop_height above
//           |               the plate's centre (our choice: the seed's release device is
//           v               not given); released at once.
//       `.                  plate: centre at the origin, normal (sin a, 0, cos a): it faces
//         `. plate          up and toward +x, so the material bounces toward +x.
//           `.
//   ---|--m1--|--m2--|--m3--|---   box rim at z = box_rim_z; the boxes are x intervals
//     e0     e1     e2     e3      [e0, e1), [e1, e2), [e2, e3)
//
// Collecting: a clump whose centre drops below the rim is counted in the box over which
// it is, or as missed outside [e0, e3), and removed (the piles in the boxes are not
// simulated, PHYSICS.md §3 removal). The run ends when every clump is counted or at
// max_time; what is left (on the plate) is reported as remaining.
// Default box edges (our choice, the seed's Fig. A-3 gives no dimensions): with the default
// drop (1.8 m/s at the plate) the material leaves the plate's lower edge (x = 0.053 m,
// z = -0.053 m) and crosses the rim mostly between x = 0.06 and 0.12 m; the edges 0, 0.08,
// 0.11, 0.20 m cut that spread so that m1 takes the slow (sliding) part, m2 the bulk and
// m3 the bouncing tail, which grows with the COR (tests/engine/dem/calibration).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/calibration/calibration_particles.h"
#include "engine/dem/transport/dem_settings.h"

namespace sorter::engine::dem {

struct PlateImpactConfig {
  CalibrationParticles particles;
  DemSettings dem;
  std::string plate_material = "SW";  // pair code of the plate's cover. Default "SW"
  double plate_angle_deg = 45.0;      // deg from horizontal, in (0, 90). Default 45 (seed)
  double plate_length = 0.15;         // m along the slope, > 0. Default 0.15
  double plate_width = 0.10;          // m across, > 0. Default 0.10
  double drop_mass = 0.2;             // kg, > 0. Default 0.2 (seed: 200 g)
  double drop_height = 0.15;          // m from the plate's centre to the block's bottom, > 0
  double block_width = 0.03;          // m, the block's square footprint, > 0. Default 0.03
  std::array<double, 4> box_edges{0.0, 0.08, 0.11, 0.20};  // m, x, increasing
  double box_rim_z = -0.10;           // m, below the plate's lower edge. Default -0.10
  double max_time = 3.0;              // s, > 0. Default 3
  double gravity = 9.81;              // m/s^2, > 0
  std::vector<uint64_t> seeds{1};
  int threads = 1;
};

struct PlateImpactRun {
  uint64_t seed = 0;
  std::array<double, 3> fractions{};  // mass in m1, m2, m3 over the dropped mass
  double missed_fraction = 0.0;       // fell outside the boxes
  double remaining_fraction = 0.0;    // still above the rim at the end (on the plate)
  long long clumps = 0;
  double end_time = 0.0;              // s
  long long sphere_steps = 0;
  double wall_time_seconds = 0.0;
};

struct PlateImpactResult {
  std::vector<PlateImpactRun> runs;
  std::array<double, 3> mean_fractions{};
  std::array<double, 3> std_fractions{};  // sample standard deviation over runs
};

EngineError ValidatePlateImpact(const PlateImpactConfig& config);
EngineError RunPlateImpact(const PlateImpactConfig& config, RunObserver& observer, PlateImpactResult* out);

}  // namespace sorter::engine::dem
