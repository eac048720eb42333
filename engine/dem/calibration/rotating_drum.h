// The dynamic angle of repose (seed Appendix A.2): a drum filled to a fraction of its
// volume turns about its horizontal axis; the free surface of the bed tilts to an angle
// that depends on particle-particle and particle-wall friction and on the speed. The seed
// fills 30 % and turns at 10, 15 and 20 rpm.
//
// Procedure of one run (one DemWorld per speed and seed):
//  1. fill: fill_fraction of the drum's volume at packing_fraction, in whole clumps, on
//     the lattice of calibration_particles.h from the bottom of the drum up; in up to 8
//     batches 0.15 s apart when the loose lattice cannot hold them all at once (clumps:
//     their bounding spheres pack far looser than the settled bed). The drum turns from
//     the start; the times below count from the end of the fill;
//  2. turn at the speed for settle_time plus spin_up_revolutions turns (the bed settles,
//     then the mantle must carry it up to its dynamic angle: about a tenth of a turn, so
//     the spin-up is counted in turns, not seconds, or a slow drum would be measured early);
//  3. then every sample_interval for measure_time, fit the free surface (surface_fit.h:
//     FitDrumSurface) over the central +- profile_half_width R of the drum, with bins of
//     one particle diameter; the run's angle is the mean over the samples.
// Walls: drum_walls.h (a polygon of moving plates; frictionless fixed end caps).
//
// Refused: a fill fraction outside (0, 1), and a speed at or past centrifuging, where the
// bed would stick to the mantle: the critical speed n_c = (1/2 pi) sqrt(g / R) rev/s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/calibration/calibration_particles.h"
#include "engine/dem/transport/dem_settings.h"

namespace sorter::engine::dem {

struct RotatingDrumConfig {
  CalibrationParticles particles;
  DemSettings dem;
  std::string wall_material = "SW";   // the mantle's pair code (seed: steel, or belt rubber "CB")
  double radius = 0.05;               // m, R, in (0, 1]. Default 0.05
  double depth = 0.025;               // m, along the axis, in (0, 1]. Default 0.025
  int wall_segments = 48;             // mantle plates, in [12, 720]. Default 48
  double fill_fraction = 0.3;         // of the drum volume, in (0, 1). Default 0.3 (seed)
  double packing_fraction = 0.6;      // of the settled bed, in (0, 0.74]. Default 0.6 (our choice)
  std::vector<double> speeds_rpm{10.0, 15.0, 20.0};  // each in (0, 60 n_c). Default: the seed's
  double settle_time = 0.3;           // s, >= 0. Default 0.3
  double spin_up_revolutions = 0.25;  // turns after settling, >= 0. Default 0.25
  double measure_time = 1.0;          // s, > 0. Default 1.0
  double sample_interval = 0.05;      // s, in [time_step, measure_time]. Default 0.05
  double profile_half_width = 0.5;    // of R, in (0, 1). Default 0.5
  // Friction of the fixed end caps (drum_walls.h); their COR is the mantle's.
  double end_cap_sliding_friction = 0.0;  // [-], >= 0. Default 0 (frictionless)
  double gravity = 9.81;              // m/s^2, > 0
  std::vector<uint64_t> seeds{1};
  int threads = 1;
};

struct RotatingDrumPoint {
  double speed_rpm = 0.0;
  uint64_t seed = 0;
  double angle_deg = 0.0;        // mean over the samples
  double angle_std_deg = 0.0;    // spread over the samples (time fluctuation)
  // The tilt of the line from the axis to the bed's centre of mass from the vertical: for a
  // flat surface the same angle as the surface's, an integral over the whole bed and so far
  // less noisy than a fit of its upper profile (a cross-check, and what a small bed reads
  // best); mean over the samples.
  double centroid_angle_deg = 0.0;
  int samples = 0;
  long long clumps = 0;
  long long lost = 0;
  long long sphere_steps = 0;
  double wall_time_seconds = 0.0;
};

struct RotatingDrumSpeed {
  double speed_rpm = 0.0;
  double mean_angle_deg = 0.0;   // over seeds
  double std_angle_deg = 0.0;    // sample standard deviation over seeds (0 for one seed)
  double mean_centroid_angle_deg = 0.0;
};

struct RotatingDrumResult {
  std::vector<RotatingDrumPoint> points;  // speed-major, then seed
  std::vector<RotatingDrumSpeed> speeds;
  double critical_speed_rpm = 0.0;
};

// 60 n_c: the speed in rpm at which the bed centrifuges.
double CriticalDrumSpeedRpm(double radius, double gravity);

EngineError ValidateRotatingDrum(const RotatingDrumConfig& config);
EngineError RunRotatingDrum(const RotatingDrumConfig& config, RunObserver& observer, RotatingDrumResult* out);

}  // namespace sorter::engine::dem
