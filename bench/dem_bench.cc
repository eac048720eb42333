// DEM throughput on a settled dense bed (bench/dem_bed.h): sphere-steps per second at 5k,
// 20k and 50k spheres, 1 and 2 threads. Each bed is settled once (on two threads,
// untimed; the bigger beds are tiles of the 5k one) and then timed at both thread counts; the side-by-side comparison
// with LAMMPS is scripts/bench_dem_vs_lammps.sh.
//
//   build/bench/dem_bench [--benchmark_filter=50000]
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "bench/dem_bed.h"

namespace sorter::bench {
namespace {

// Poured once (the 5000-sphere tile), tiled for the bigger beds; kept for all runs.
Bed* SettledBed(int n) {
  static std::vector<engine::dem::NewClump> tile;
  static std::map<int, std::unique_ptr<Bed>> beds;
  auto& bed = beds[n];
  if (bed) return bed.get();
  const BedSpec spec = SpecFor(n);
  if (tile.empty()) {
    auto poured = PourTile(spec, 2);
    if (!poured) return nullptr;
    tile = Clumps(poured->world->state());
    if (spec.tiles_x * spec.tiles_y == 1) bed = std::move(poured);
  }
  if (!bed) bed = TileBed(tile, spec, 2);
  return bed.get();
}

void BM_SettledBed(benchmark::State& state) {
  Bed* bed = SettledBed(static_cast<int>(state.range(0)));
  if (!bed) {
    state.SkipWithError("bed: model or settling failed");
    return;
  }
  engine::dem::DemWorld& world = *bed->world;
  world.SetThreads(static_cast<int>(state.range(1)));
  world.Step();  // the new thread count's work split
  const engine::dem::StepProfile before = world.profile();
  for (auto _ : state) world.Step();
  const engine::dem::StepProfile& prof = world.profile();
  state.counters["sphere_steps/s"] =
      benchmark::Counter(static_cast<double>(prof.sphere_steps - before.sphere_steps), benchmark::Counter::kIsRate);
  state.counters["contacts/sphere"] = static_cast<double>(world.contact_count()) / state.range(0);
  state.counters["settle_steps"] = bed->settle_steps;
  // Where the time goes, per stage, as a share of the timed steps.
  double total = 0.0;
  for (size_t s = 0; s < prof.seconds.size(); ++s) total += prof.seconds[s] - before.seconds[s];
  for (int s = 0; s < static_cast<int>(engine::dem::Stage::kCount); ++s) {
    state.counters[std::string("%") + engine::dem::StageName(static_cast<engine::dem::Stage>(s))] =
        100.0 * (prof.seconds[s] - before.seconds[s]) / total;
  }
}
BENCHMARK(BM_SettledBed)
    ->ArgsProduct({{5000, 20000, 50000}, {1, 2}})
    ->ArgNames({"spheres", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

}  // namespace
}  // namespace sorter::bench

BENCHMARK_MAIN();
