// The adjustment study's cost (DESIGN.md §5 target: the full table, 11 velocities x 2
// materials x 2 stages, in <= 5 s on 2 cores) and its flight integrators side by side.
//
//   build/bench/adjustment_bench --benchmark_filter=Table
#include <benchmark/benchmark.h>

#include "engine/adjust/adjustment_study.h"
#include "engine/adjust/seed_materials.h"

namespace sorter::engine {
namespace {

void BM_FullAdjustmentTable(benchmark::State& state) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  c.work_precision.enabled = false;
  c.threads = static_cast<int>(state.range(0));
  long long evaluations = 0;
  for (auto _ : state) {
    AdjustmentStudyResult r;
    const EngineError e = RunAdjustmentStudy(c, NullObserver(), &r);
    if (!e.ok()) state.SkipWithError(e.message.c_str());
    for (const auto& row : r.rows) evaluations += row.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["rows"] = 22;
}
BENCHMARK(BM_FullAdjustmentTable)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)
    ->ReportAggregatesOnly(false)->UseRealTime();

// The 12 flights of one O.1 evaluation at 1.1 m/s with each integrator setting.
void BM_TwelveFlights(benchmark::State& state, Integrator integrator, double step, double tolerance) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  AdjustmentModel m = MakeAdjustmentModel(c, c.materials[1], 1.1);
  m.integration = {integrator, step, tolerance, tolerance * 1e-3};
  const PlacedSorter placed = PlaceSorter(m, {});
  long steps = 0;
  for (auto _ : state) {
    const Evaluation e = EvaluateGeometry(m, placed);
    steps += e.steps;
    benchmark::DoNotOptimize(e);
  }
  state.counters["steps/eval"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_TwelveFlights, seed_euler_1e-4, Integrator::kForwardEuler, 1e-4, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TwelveFlights, rk4_1e-3_default, Integrator::kRungeKutta4, 1e-3, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TwelveFlights, dopri45_tol_1e-6, Integrator::kDormandPrince45, 1e-3, 1e-6)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sorter::engine

BENCHMARK_MAIN();
