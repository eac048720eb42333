// What leaving out unused subsystems saves (PHYSICS.md §7, issue "leave out what a scene
// does not need"), side by side in one run:
//  - a sorting run that never fires (accept material only): with pruning its world has no
//    forcing stage and no air field; without, the idle forcing stage runs every step;
//  - the grid air field a never-firing run no longer reads: an imported CFD field of
//    200 x 81 x 81 nodes (31 MB of float64), read and checked as the worker would.
//
//   build/bench/sorting_pruning_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/fluid/grid_field.h"
#include "engine/sorting/run/sorting_run.h"
#include "storage/grid_field_file.h"

namespace sorter {
namespace {

using engine::sorting::SortingRunConfig;

SortingRunConfig NeverFiring(bool prune) {
  SortingRunConfig c;
  engine::sorting::SortingMaterial brick;
  brick.name = "brick";
  brick.pair_code = "B";
  (void)engine::dem::LoadBuiltinClumpLibrary("brick", &brick.library);
  c.materials = {brick};
  c.geometry.belt_velocity = 1.5;
  c.geometry.belt_width = 0.04;
  c.feed_box = engine::geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
  c.mass_flow = 0.05;
  c.dem.time_step = 2.5e-5;
  c.duration = 1.0;
  c.warmup = 0.5;
  c.model = engine::sorting::SortingModelKind::kLineScan;
  c.arrangement_source = engine::sorting::ArrangementSource::kOptimiseAtMeasuredVelocity;
  c.arrangement.accept_x = 0.25;
  c.arrangement.activation_x = 0.03;
  c.arrangement.activation_duration = 5e-3;
  c.adjustment.ga.population = 60;
  c.adjustment.ga.max_generations = 20;
  c.adjustment.threads = 1;
  c.prune_unused_subsystems = prune;
  return c;
}

void BM_NeverFiringSortingRun(benchmark::State& state) {
  const SortingRunConfig c = NeverFiring(state.range(0) != 0);
  double fluid_seconds = 0.0;
  for (auto _ : state) {
    engine::sorting::SortingRunResult r;
    const engine::EngineError e = engine::sorting::RunSorting(c, engine::NullObserver(), &r);
    if (!e.ok()) state.SkipWithError(e.message.c_str());
    fluid_seconds += r.summary.subsystems.fluid_seconds;
    benchmark::DoNotOptimize(r);
  }
  state.counters["fluid_s"] = benchmark::Counter(fluid_seconds, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_NeverFiringSortingRun)->ArgName("pruned")->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1)
    ->Repetitions(3)->UseRealTime();

std::string GridFile() {
  static const std::string path = [] {
    storage::GridFieldRecord g;
    const int nx = 200, ny = 81, nz = 81;
    for (int i = 0; i < nx; ++i) g.x.push_back(1e-3 * i * 0.5);
    for (int j = 0; j < ny; ++j) g.y.push_back(-0.02 + 0.04 * j / (ny - 1));
    for (int k = 0; k < nz; ++k) g.z.push_back(-0.02 + 0.04 * k / (nz - 1));
    g.u.assign(3u * nx * ny * nz, 0.0);
    for (size_t n = 0; n < g.u.size(); n += 3) g.u[n] = 100.0 * std::exp(-static_cast<double>(n % 997) / 300.0);
    g.source = "sorting_pruning_bench";
    const std::string p = "/tmp/sorting_pruning_bench_grid.h5";
    if (!storage::WriteGridFieldFile(p, g).ok()) std::fprintf(stderr, "cannot write %s\n", p.c_str());
    return p;
  }();
  return path;
}

void BM_GridFieldLoad(benchmark::State& state) {
  const std::string path = GridFile();
  for (auto _ : state) {
    storage::GridFieldRecord g;
    if (!storage::ReadGridFieldFile(path, &g).ok()) state.SkipWithError("read failed");
    std::shared_ptr<const engine::fluid::GridField> field;
    const engine::EngineError e = engine::fluid::GridField::Create(
        engine::fluid::GridFieldData{std::move(g.x), std::move(g.y), std::move(g.z), std::move(g.u)}, &field);
    if (!e.ok()) state.SkipWithError(e.message.c_str());
    benchmark::DoNotOptimize(field);
  }
}
BENCHMARK(BM_GridFieldLoad)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sorter

BENCHMARK_MAIN();
