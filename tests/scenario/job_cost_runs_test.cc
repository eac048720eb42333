// The cost estimate against what runs measure (the sphere-steps and particle counts the
// engine reports in the results): the estimate is meant as an upper end for quotas, so it
// must not fall below the measurement, nor overshoot it so far that honest jobs are
// refused. Tolerance: measured <= estimate <= 4 x measured for the DEM units (the
// estimate's fed particles stay kBeltTimeFactor x the belt time on the belt, and a
// calibration fill is estimated from a loose packing).
#include <gtest/gtest.h>

#include <string>

#include "engine/core/run_observer.h"
#include "scenario/job_cost.h"
#include "tests/scenario/cost_of.h"
#include "tests/common/scenario_json.h"
#include "tests/common/temp_dir.h"
#include "worker/job_runner.h"

namespace sorter::scenario {
namespace {

v1::Scenario Load(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/" + name);
}

v1::Results RunToResults(const v1::Scenario& s) {
  test_util::TempDir dir;
  v1::Results r;
  worker::RunRequest request{"cost", dir.File("r.h5"), 2};
  const Status st = worker::RunScenario(s, request, engine::NullObserver(), &r);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return r;
}

void ExpectUpperEnd(double estimate, double measured, const std::string& what) {
  EXPECT_GE(estimate, measured) << what;
  EXPECT_LE(estimate, 4.0 * measured) << what;
  std::printf("%s: estimate %.4g, measured %.4g, ratio %.2f\n", what.c_str(), estimate, measured, estimate / measured);
}

TEST(JobCostAgainstRuns, TransportPoint) {
  const v1::Scenario s = Load("small_transport.json");
  const JobCost c = CostOf(s);
  const v1::Results r = RunToResults(s);
  double steps = 0, peak = 0;
  for (const auto& p : r.transport().points()) {
    steps += static_cast<double>(p.sphere_steps());
    peak = std::max(peak, static_cast<double>(p.peak_clumps()));
  }
  ExpectUpperEnd(c.sphere_steps, steps, "transport sphere-steps");
  ExpectUpperEnd(static_cast<double>(c.peak_particles), peak, "transport peak particles");
}

TEST(JobCostAgainstRuns, SortingRun) {
  const v1::Scenario s = Load("small_sorting.json");
  const JobCost c = CostOf(s);
  const v1::Results r = RunToResults(s);
  ASSERT_GT(r.sorting().summary_size(), 0);
  ExpectUpperEnd(c.sphere_steps, static_cast<double>(r.sorting().summary(0).sphere_steps()), "sorting sphere-steps");
  EXPECT_NEAR(c.simulated_seconds, r.sorting().summary(0).simulated_time(), 1e-9);
}

TEST(JobCostAgainstRuns, StaticRepose) {
  const v1::Scenario s = Load("calibration/small_static_repose.json");
  const JobCost c = CostOf(s);
  const v1::Results r = RunToResults(s);
  double steps = 0, time = 0;
  for (const auto& run : r.static_repose().runs()) {
    steps += static_cast<double>(run.sphere_steps());
    time += run.simulated_time();
  }
  ExpectUpperEnd(c.sphere_steps, steps, "static repose sphere-steps");
  ExpectUpperEnd(c.simulated_seconds, time, "static repose simulated seconds");
}

TEST(JobCostAgainstRuns, RotatingDrum) {
  const v1::Scenario s = Load("calibration/small_rotating_drum.json");
  const JobCost c = CostOf(s);
  const v1::Results r = RunToResults(s);
  double steps = 0;
  for (const auto& p : r.rotating_drum().points()) steps += static_cast<double>(p.sphere_steps());
  ExpectUpperEnd(c.sphere_steps, steps, "rotating drum sphere-steps");
}

}  // namespace
}  // namespace sorter::scenario
