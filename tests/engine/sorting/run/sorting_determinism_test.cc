// Determinism (DEVELOPERS.md standards): the same scenario, seed and thread count give
// identical results, bit for bit: fates, nozzle log and rates; another seed gives another
// feed and so other fates.
#include <gtest/gtest.h>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/same_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

SortingRunConfig Small(uint64_t seed) {
  SortingRunConfig c = testing::TestSortingConfig(1.5, 0.5);
  c.geometry.belt_width = 0.04;
  c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
  c.mass_flow = 0.03;
  c.duration = 0.9;
  c.warmup = 0.6;
  c.model = SortingModelKind::kTracking;
  c.valves.mode = ValveMode::kLagged;
  c.detection.position_noise = 2e-4;      // the noise and misclassification draws are seeded too
  c.detection.misclassification = 0.05;
  c.seed = seed;
  c.threads = 2;
  return c;
}

SortingRunResult RunOnce(const SortingRunConfig& c) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  return r;
}

TEST(SortingDeterminism, SameSeedAndThreadsGiveIdenticalResults) {
  const SortingRunResult a = RunOnce(Small(3));
  const SortingRunResult b = RunOnce(Small(3));
  ASSERT_GT(a.fates.size(), 10u);
  ASSERT_GT(a.nozzle_log.size(), 5u);
  testing::ExpectSameRun(a, b);
}

TEST(SortingDeterminism, AnotherSeedGivesAnotherRun) {
  const SortingRunResult a = RunOnce(Small(3));
  const SortingRunResult b = RunOnce(Small(4));
  bool differs = a.fates.size() != b.fates.size();
  for (size_t k = 0; !differs && k < a.fates.size(); ++k) differs = a.fates[k].time != b.fates[k].time;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace sorter::engine::sorting
