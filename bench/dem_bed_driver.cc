// Our side of scripts/bench_dem_vs_lammps.sh: pours and settles the bed of bench/dem_bed.h
// once, optionally writes it for LAMMPS, then times steps on request, so the script can
// interleave our runs with LAMMPS's without settling again.
//
//   dem_bed_driver --n 20000 [--settle-threads 2] [--tile-file FILE] [--lammps-dir DIR]
//
// The 5000-sphere tile (dem_bed.h) is read from --tile-file when it exists, else poured,
// settled and written there, so several drivers (one per bed size) pour it once.
//
// Prints "READY ..." when settled, then reads lines "THREADS STEPS" from stdin and answers
// each with one "RESULT threads=.. steps=.. seconds=.. sphere_steps_per_s=.." line; "quit"
// or end of input ends it. With --lammps-dir it writes DIR/bed_N.data (the settled
// spheres, positions and velocities) and DIR/bed_N.vars (LAMMPS variables: the same
// k_n, gamma_n, k_t, friction, box and skin, from our model's own coefficients).
//
// Instructions per sphere-step (docs/dem-performance.md): under
//   printf "1 200\nquit\n" | valgrind --tool=callgrind --instr-atstart=no dem_bed_driver --n 5000 ...
// only the timed steps are counted.

// Callgrind's client requests (no-ops outside valgrind); without valgrind's headers, none.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "bench/dem_bed.h"

namespace {

using sorter::bench::Bed;

// LAMMPS gran/hooke/history: F_n = k_n delta - m* gamma_n v_n, F_t = -k_t xi (gamma_t = 0),
// with m* = m_i m_j / (m_i + m_j) between spheres and m_i at a wall (fix wall/gran). Ours:
// k_n = m* k_n_per_mass, gamma_n = m* gamma_n_per_mass, k_t = k_n 2(1-nu)/(2-nu). With one
// sphere size, k_n is a constant per contact kind, so these are the same forces.
bool WriteLammps(const Bed& bed, const std::string& dir) {
  const auto& model = bed.model;
  const double m = model.config().shapes[0].mass;
  const std::string base = dir + "/bed_" + std::to_string(bed.spec.spheres());
  FILE* v = std::fopen((base + ".vars").c_str(), "w");
  if (!v) return false;
  std::fprintf(v, "# from dem_bed_driver: our model's coefficients for N = %d spheres of mass %.10g kg\n", bed.spec.spheres(), m);
  sorter::bench::WriteLammpsContactVars(v, model, 0.5 * m, m, bed.hx, bed.hy);
  std::fclose(v);
  FILE* d = std::fopen((base + ".data").c_str(), "w");
  if (!d) return false;
  const auto& s = bed.world->state();
  const double margin = 0.01;
  std::fprintf(d, "LAMMPS data file: settled bed of %zu spheres (dem_bed_driver)\n\n%zu atoms\n1 atom types\n\n",
               s.size(), s.size());
  std::fprintf(d, "%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n%.10g %.10g zlo zhi\n\nAtoms # sphere\n\n",
               -bed.hx - margin, bed.hx + margin, -bed.hy - margin, bed.hy + margin, -margin,
               bed.height + margin);
  for (size_t k = 0; k < s.size(); ++k) {
    std::fprintf(d, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", k + 1, bed.spec.diameter, bed.spec.density,
                 s.position[k].x(), s.position[k].y(), s.position[k].z());
  }
  std::fprintf(d, "\nVelocities\n\n");
  for (size_t k = 0; k < s.size(); ++k) {
    const Eigen::Vector3d w = s.orientation[k] * s.body_rate[k];
    std::fprintf(d, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", k + 1, s.velocity[k].x(), s.velocity[k].y(),
                 s.velocity[k].z(), w.x(), w.y(), w.z());
  }
  std::fclose(d);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 0, settle_threads = 2;
  std::string lammps_dir, tile_file;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--n")) {
      n = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--settle-threads")) {
      settle_threads = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--tile-file")) {
      tile_file = argv[k + 1];
    } else if (!std::strcmp(argv[k], "--lammps-dir")) {
      lammps_dir = argv[k + 1];
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[k]);
      return 2;
    }
  }
  if (n < 1) {
    std::fprintf(stderr, "usage: dem_bed_driver --n N [--settle-threads T] [--tile-file F] [--lammps-dir DIR]\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sorter::bench::BedSpec spec = sorter::bench::SpecFor(n);
  std::vector<sorter::engine::dem::NewClump> tile;
  std::unique_ptr<Bed> bed;
  if (tile_file.empty() || !sorter::bench::LoadClumps(tile_file, &tile) || tile.size() != static_cast<size_t>(spec.n)) {
    tile.clear();
    std::fprintf(stderr, "pouring a tile of %d spheres\n", spec.n);
    bed = sorter::bench::PourTile(spec, settle_threads, /*verbose=*/true);
    if (!bed) {
      std::fprintf(stderr, "bed: pouring failed\n");
      return 1;
    }
    tile = sorter::bench::Clumps(bed->world->state());
    if (!tile_file.empty() && !sorter::bench::SaveClumps(tile, tile_file)) {
      std::fprintf(stderr, "cannot write %s\n", tile_file.c_str());
      return 1;
    }
  }
  if (!bed || spec.tiles_x * spec.tiles_y > 1) {
    std::fprintf(stderr, "%d x %d tiles of %d spheres\n", spec.tiles_x, spec.tiles_y, spec.n);
    bed = sorter::bench::TileBed(tile, spec, settle_threads, /*verbose=*/true);
    if (!bed) {
      std::fprintf(stderr, "bed: tiling failed\n");
      return 1;
    }
  }
  if (!lammps_dir.empty() && !WriteLammps(*bed, lammps_dir)) {
    std::fprintf(stderr, "cannot write to %s\n", lammps_dir.c_str());
    return 1;
  }
  const double settle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("READY n=%d settle_steps=%d settle_seconds=%.1f contacts_per_sphere=%.3f kernel=%s\n", spec.spheres(),
              bed->settle_steps, settle_s, static_cast<double>(bed->world->contact_count()) / spec.spheres(),
              sorter::engine::dem::StepKernelName(bed->world->kernel()));
  std::fflush(stdout);
  std::string line;
  while (std::getline(std::cin, line)) {
    int threads = 0, steps = 0;
    if (line == "quit" || std::sscanf(line.c_str(), "%d %d", &threads, &steps) != 2 || threads < 1 || steps < 1) break;
    bed->world->SetThreads(threads);
    if (!bed->world->Step().ok()) return 1;  // untimed: the new thread count's work split
    const sorter::engine::dem::StepProfile before = bed->world->profile();
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    // Under `valgrind --tool=callgrind --instr-atstart=no` only the timed steps are counted
    // (instructions per sphere-step); outside valgrind these are no-ops.
    CALLGRIND_START_INSTRUMENTATION;
    // Each step's wall time too: on a shared machine the mean rate mixes the engine's
    // steady step with the steps another tenant interrupted (a synchronised two-thread
    // step waits whenever either core is taken); the median shows the steady one.
    std::vector<double> step_us(static_cast<size_t>(steps));
    for (int k = 0; k < steps; ++k) {
      const auto s0 = std::chrono::steady_clock::now();
      if (!bed->world->Step().ok()) return 1;
      step_us[static_cast<size_t>(k)] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s0).count();
    }
    CALLGRIND_STOP_INSTRUMENTATION;
    std::sort(step_us.begin(), step_us.end());
    auto quantile = [&](double q) { return step_us[static_cast<size_t>(q * static_cast<double>(steps - 1))]; };
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    std::printf(
        "RESULT threads=%d steps=%d seconds=%.4f cpu_percent=%.1f sphere_steps_per_s=%.6g contacts_per_sphere=%.3f "
        "median_step_us=%.1f p90_step_us=%.1f\n",
        threads, steps, seconds, 100.0 * cpu / seconds / threads, static_cast<double>(spec.spheres()) * steps / seconds,
        static_cast<double>(bed->world->contact_count()) / spec.spheres(), quantile(0.5), quantile(0.9));
    // Where the time went, per stage (us per step): on stderr, the script reads stdout.
    const sorter::engine::dem::StepProfile& after = bed->world->profile();
    std::fprintf(stderr, "STAGES threads=%d", threads);
    for (size_t s = 0; s < after.seconds.size(); ++s) {
      std::fprintf(stderr, " %s=%.1f", sorter::engine::dem::StageName(static_cast<sorter::engine::dem::Stage>(s)),
                   1e6 * (after.seconds[s] - before.seconds[s]) / steps);
    }
    std::fprintf(stderr, "\n");
    std::fflush(stdout);
  }
  return 0;
}
