// DEM throughput on a settled dense bed (the baseline the LAMMPS comparison of the DEM
// issue will be measured against): sphere-steps per second at 1 and 2 threads.
//
//   build/bench/dem_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;

// A bed of about n spheres poured into an open box and settled.
struct Bed {
  DemModel model;
  std::unique_ptr<DemWorld> world;
};

std::unique_ptr<Bed> MakeBed(int n, int threads) {
  auto bed = std::make_unique<Bed>();
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, 2541.0, 0)};
  c.pairs.Set("P", "P", {0.2, 0.5, 0.0});
  c.pairs.Set("P", "W", {0.2, 0.5, 0.0});
  const int side = static_cast<int>(std::ceil(std::sqrt(n / 10.0)));
  const double half = 0.5 * side * 2.1 * kRadius + 1e-3;
  auto add = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double hv) {
    geometry::WallProperties p;
    p.id = geometry::WallId{static_cast<int>(c.walls.plates.size())};
    p.name = "wall";
    p.material = "W";
    c.walls.plates.push_back(geometry::MakePlate(centre, u, v, half, hv, geometry::PlateSides::kOneSided, p));
  };
  const double height = 0.1;
  add({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, half);
  add({-half, 0, height}, {0, 1, 0}, {0, 0, 1}, height);
  add({half, 0, height}, {0, 0, 1}, {0, 1, 0}, height);
  add({0, -half, height}, {0, 0, 1}, {1, 0, 0}, height);
  add({0, half, height}, {1, 0, 0}, {0, 0, 1}, height);
  if (!DemModel::Build(c, &bed->model).ok()) return nullptr;
  bed->world = std::make_unique<DemWorld>(bed->model, threads);
  const double pitch = 2.05 * kRadius;
  int placed = 0;
  for (int layer = 0; placed < n; ++layer) {
    for (int ix = 0; ix < side && placed < n; ++ix) {
      for (int iy = 0; iy < side && placed < n; ++iy) {
        const Eigen::Vector3d p(-half + 1.5 * kRadius + ix * pitch, -half + 1.5 * kRadius + iy * pitch,
                                1.1 * kRadius + layer * pitch);
        placed += bed->world->AddClump(0, p, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()).ok();
      }
    }
  }
  for (int k = 0; k < 3000; ++k) bed->world->Step();  // let it sag into contact (30 ms)
  return bed;
}

void BM_SettledBed(benchmark::State& state) {
  auto bed = MakeBed(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!bed) {
    state.SkipWithError("model");
    return;
  }
  const long long before = bed->world->profile().sphere_steps;
  for (auto _ : state) bed->world->Step();
  state.counters["sphere_steps/s"] =
      benchmark::Counter(static_cast<double>(bed->world->profile().sphere_steps - before), benchmark::Counter::kIsRate);
  state.counters["contacts/sphere"] = static_cast<double>(bed->world->contact_count()) / state.range(0);
  // Where the time goes, per stage, as a share of the step.
  const StepProfile& prof = bed->world->profile();
  double total = 0.0;
  for (double s : prof.seconds) total += s;
  for (int s = 0; s < static_cast<int>(Stage::kCount); ++s) {
    state.counters[std::string("%") + StageName(static_cast<Stage>(s))] = 100.0 * prof.seconds[s] / total;
  }
}
BENCHMARK(BM_SettledBed)->Args({5000, 1})->Args({5000, 2})->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();

}  // namespace
}  // namespace sorter::engine::dem

BENCHMARK_MAIN();
