// A scene gets only the subsystems it uses (PHYSICS.md §7). The sorting run builds its jets
// (air field, nozzle bar, drag forcing) at the first valve command, the tracker only for the
// tracking model and the feed inlet only for a mass flow; each rule is checked here, and so
// is that pruning leaves the results bit-identical (the same run with every subsystem built
// from the start gives the same fates, nozzle log and rates).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/same_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

using testing::NarrowBeltConfig;

SortingRunResult RunOnce(const SortingRunConfig& c) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  return r;
}

TEST(SortingPruning, RunThatNeverFiresBuildsNoJetsAndSpendsNoTimeInFluidCode) {
  SortingRunConfig c = NarrowBeltConfig(0.0);
  c.materials.pop_back();  // brick only: nothing is ever classified reject
  c.materials[0].mass_fraction = 1.0;
  c.model = SortingModelKind::kLineScan;
  c.shadow_predictions = false;  // the shadow predictions would build the tracker
  const SortingRunResult pruned = RunOnce(c);
  ASSERT_GT(pruned.fates.size(), 5u);
  EXPECT_EQ(pruned.summary.activations, 0);
  EXPECT_TRUE(pruned.nozzle_log.empty());
  const SortingSubsystems& s = pruned.summary.subsystems;
  EXPECT_FALSE(s.jets);
  EXPECT_TRUE(std::isnan(s.jets_built_at));
  EXPECT_EQ(s.fluid_seconds, 0.0);  // the world has no forcing stage at all
  EXPECT_EQ(s.coupled_clump_steps, 0);
  EXPECT_FALSE(s.tracker);
  EXPECT_TRUE(s.feed_inlet);

  c.prune_unused_subsystems = false;
  const SortingRunResult full = RunOnce(c);
  EXPECT_TRUE(full.summary.subsystems.jets);
  EXPECT_EQ(full.summary.subsystems.jets_built_at, 0.0);
  EXPECT_GT(full.summary.subsystems.fluid_seconds, 0.0);  // the idle forcing stage still runs every step
  testing::ExpectSameRun(pruned, full);
}

TEST(SortingPruning, JetsAreBuiltAtTheFirstCommandAndResultsDoNotChange) {
  SortingRunConfig c = NarrowBeltConfig(0.5);
  c.model = SortingModelKind::kTracking;
  const SortingRunResult pruned = RunOnce(c);
  ASSERT_FALSE(pruned.nozzle_log.empty());
  const SortingSubsystems& s = pruned.summary.subsystems;
  EXPECT_TRUE(s.jets);
  EXPECT_TRUE(s.tracker);
  EXPECT_EQ(s.jets_built_at, pruned.nozzle_log.front().issued_at);
  EXPECT_GT(s.coupled_clump_steps, 0);

  c.prune_unused_subsystems = false;
  const SortingRunResult full = RunOnce(c);
  EXPECT_EQ(full.summary.subsystems.coupled_clump_steps, s.coupled_clump_steps);
  testing::ExpectSameRun(pruned, full);
}

TEST(SortingPruning, ExplicitParticlesOnlyBuildNoFeedInlet) {
  SortingRunConfig c = NarrowBeltConfig(0.0);
  c.materials.pop_back();
  c.materials[0].mass_fraction = 1.0;
  c.mass_flow = 0.0;
  c.warmup = 0.0;  // optimised at once, at the belt velocity (no crossings yet)
  c.duration = 0.3;
  c.model = SortingModelKind::kIdealConstantVelocity;
  c.shadow_predictions = false;  // the shadow predictions would build the tracker
  c.particles.push_back({0, 0, Eigen::Vector3d(-0.2, 0.02, 0.01), Eigen::Vector3d(1.5, 0.0, 0.0)});
  const SortingRunResult r = RunOnce(c);
  EXPECT_FALSE(r.summary.subsystems.feed_inlet);
  EXPECT_FALSE(r.summary.subsystems.tracker);
  EXPECT_FALSE(r.summary.subsystems.jets);
  EXPECT_EQ(r.summary.inserted, 1);
}

}  // namespace
}  // namespace sorter::engine::sorting
