// Measures the three experiments with the seed's Tab. 1 parameters and the sand-lime brick
// clumps, over several seeds, and prints the values with their spread: what a calibration
// would be given as targets. Not a test (minutes of run time); run by hand:
//   dem_calibration_tab1_report pile|drum|plate [seed]
// (one seed given: only that run; otherwise the seeds below).
// The step is the engine's coarsest legal one (t_c / 20 = 2.5e-5 s) instead of the seed's
// 1e-5 s, to keep the report to minutes on one core.
#include <cstdio>
#include <string>
#include <vector>

#include "engine/dem/calibration/plate_impact.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "engine/dem/calibration/static_repose.h"
#include "engine/dem/transport/builtin_clump_libraries.h"

namespace sorter::engine::dem {
namespace {

std::vector<uint64_t> g_seeds;  // from the command line; empty = each experiment's own

CalibrationParticles SandLimeBrick() {
  CalibrationParticles p;
  p.pair_code = "SB";
  if (const std::string e = LoadBuiltinClumpLibrary("sand_lime_brick", &p.library); !e.empty())
    std::fprintf(stderr, "%s\n", e.c_str());
  return p;
}

int Pile() {
  StaticReposeConfig c;
  c.particles = SandLimeBrick();
  c.dem.time_step = 2.5e-5;
  c.fill_mass = 0.2;
  c.cylinder_radius = 0.04;
  c.seeds = {1, 2};
  if (!g_seeds.empty()) c.seeds = g_seeds;
  StaticReposeResult r;
  if (EngineError e = RunStaticRepose(c, NullObserver(), &r); !e.ok()) {
    std::printf("error: %s\n", e.message.c_str());
    return 1;
  }
  for (const StaticReposeRun& x : r.runs)
    std::printf("pile seed %llu: angle %.2f deg, foot %.4f m, %d bins, %lld clumps, %lld lost, %.1f s simulated, "
                "%.1f s wall\n",
                static_cast<unsigned long long>(x.seed), x.angle_deg, x.foot_radius, x.fit_points, x.clumps, x.lost,
                x.simulated_time, x.wall_time_seconds);
  std::printf("pile: %.2f +- %.2f deg\n", r.mean_angle_deg, r.std_angle_deg);
  return 0;
}

int Drum() {
  RotatingDrumConfig c;
  c.particles = SandLimeBrick();
  c.dem.time_step = 2.5e-5;
  c.seeds = {1, 2};
  if (!g_seeds.empty()) c.seeds = g_seeds;
  RotatingDrumResult r;
  if (EngineError e = RunRotatingDrum(c, NullObserver(), &r); !e.ok()) {
    std::printf("error: %s\n", e.message.c_str());
    return 1;
  }
  for (const RotatingDrumPoint& p : r.points)
    std::printf("drum %.0f rpm seed %llu: angle %.2f +- %.2f deg (%d samples), centroid %.2f deg, %lld clumps, "
                "%lld lost, %.1f s wall\n",
                p.speed_rpm, static_cast<unsigned long long>(p.seed), p.angle_deg, p.angle_std_deg, p.samples,
                p.centroid_angle_deg, p.clumps, p.lost, p.wall_time_seconds);
  for (const RotatingDrumSpeed& s : r.speeds)
    std::printf("drum %.0f rpm: %.2f +- %.2f deg over seeds, centroid %.2f deg\n", s.speed_rpm, s.mean_angle_deg,
                s.std_angle_deg, s.mean_centroid_angle_deg);
  return 0;
}

int Plate() {
  PlateImpactConfig c;
  c.particles = SandLimeBrick();
  c.dem.time_step = 2.5e-5;
  c.drop_mass = 0.05;
  c.seeds = {1, 2, 3};
  if (!g_seeds.empty()) c.seeds = g_seeds;
  PlateImpactResult r;
  if (EngineError e = RunPlateImpact(c, NullObserver(), &r); !e.ok()) {
    std::printf("error: %s\n", e.message.c_str());
    return 1;
  }
  for (const PlateImpactRun& x : r.runs)
    std::printf("plate seed %llu: m1 %.3f m2 %.3f m3 %.3f missed %.3f remaining %.3f, %lld clumps, %.1f s wall\n",
                static_cast<unsigned long long>(x.seed), x.fractions[0], x.fractions[1], x.fractions[2],
                x.missed_fraction, x.remaining_fraction, x.clumps, x.wall_time_seconds);
  std::printf("plate: m1 %.3f +- %.3f, m2 %.3f +- %.3f, m3 %.3f +- %.3f\n", r.mean_fractions[0], r.std_fractions[0],
              r.mean_fractions[1], r.std_fractions[1], r.mean_fractions[2], r.std_fractions[2]);
  return 0;
}

}  // namespace
}  // namespace sorter::engine::dem

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (argc > 2) sorter::engine::dem::g_seeds = {std::stoull(argv[2])};
  if (what == "pile") return sorter::engine::dem::Pile();
  if (what == "drum") return sorter::engine::dem::Drum();
  if (what == "plate") return sorter::engine::dem::Plate();
  std::fprintf(stderr, "usage: %s pile|drum|plate\n", argv[0]);
  return 2;
}
