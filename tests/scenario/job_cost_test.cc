// The cost estimate (scenario/job_cost.h) on every shipped scenario, its sums over points,
// rungs, seeds and evaluations, and how the physical inputs move it. What each check
// compares against is stated with it: exact sums where the estimate is a sum by
// definition, and the direction and size of a change where an input enters a formula.
#include "scenario/job_cost.h"
#include "tests/scenario/cost_of.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"
#include "scenario/sweep_expansion.h"
#include "tests/common/scenario_json.h"

namespace sorter::scenario {
namespace {

v1::Scenario Load(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/" + name);
}

// Every scenario we ship is valid, compiles, and costs something in its kind's units.
TEST(JobCost, EveryShippedScenarioHasAnEstimateInItsKindsUnits) {
  const std::vector<std::string> files = {
      "small_adjustment.json", "seed_adjustment.json", "small_transport.json", "seed_transport.json",
      "small_sorting.json", "seed_sorting_100gs.json", "seed_sorting_500gs.json", "small_sweep.json",
      "seed_sweep_section6.json", "scenes/drop_cor.json", "scenes/box_pour.json", "scenes/incline_slide.json",
      "calibration/small_static_repose.json", "calibration/small_rotating_drum.json",
      "calibration/small_plate_impact.json", "calibration/small_calibration.json",
      "calibration/seed_calibration.json", "convergence_collision.json", "convergence_ejection.json",
      "convergence_flight_2d.json", "convergence_sorting.json"};
  for (const std::string& f : files) {
    const v1::Scenario s = Load(f);
    v1::JobSpec spec;
    *spec.mutable_scenario() = s;
    ASSERT_TRUE(ValidateJobSpec(spec).ok()) << f << ": " << ValidateJobSpec(spec).ToString();
    const JobCost c = CostOf(s);
    const RunKind* kind = FindRunKind(s.run_case());
    ASSERT_NE(kind, nullptr) << f;
    SCOPED_TRACE(f + ": " + c.ToString());
    EXPECT_GT(c.output_bytes, 0);
    EXPECT_GE(c.runs, 1);
    // Work in at least one unit; a DEM run's in all three DEM units; a kind that never
    // runs the DEM (adjustment) has no sphere-steps. (A convergence study of the 2D model
    // is a DEM kind without DEM work.)
    EXPECT_GT(c.sphere_steps + c.flight_steps, 0.0);
    if (c.sphere_steps > 0) {
      EXPECT_GT(c.simulated_seconds, 0.0);
      EXPECT_GT(c.peak_particles, 0);
    }
    if (!kind->dem) {
      EXPECT_EQ(c.sphere_steps, 0.0);
    }
    for (double u : {c.sphere_steps, c.flight_steps, c.simulated_seconds}) EXPECT_TRUE(std::isfinite(u));
  }
}

// A scene of explicit particles and no feed: exactly its spheres times its steps.
TEST(JobCost, AClosedSceneCostsItsSpheresTimesItsSteps) {
  v1::Scenario s = Load("scenes/drop_cor.json");
  const JobCost one = CostOf(s);
  const double dt = s.scene().dem().has_time_step() ? s.scene().dem().time_step() : 1e-5;
  const double steps = std::ceil(s.scene().duration() / dt);
  EXPECT_DOUBLE_EQ(one.sphere_steps, static_cast<double>(one.peak_particles) * steps);  // single spheres
  EXPECT_DOUBLE_EQ(one.simulated_seconds, s.scene().duration());
  s.mutable_scene()->set_duration(2 * s.scene().duration());
  EXPECT_NEAR(CostOf(s).sphere_steps, 2 * one.sphere_steps, static_cast<double>(one.peak_particles));
}

// A transport sums its points: three copies of one point cost three times one point.
TEST(JobCost, ATransportSumsItsPoints) {
  v1::Scenario s = Load("small_transport.json");
  s.mutable_transport()->clear_belt_velocities();
  s.mutable_transport()->add_belt_velocities(1.1);
  s.mutable_transport()->clear_mass_flows();
  s.mutable_transport()->add_mass_flows(0.1);
  const JobCost one = CostOf(s);
  for (int i = 0; i < 2; ++i) s.mutable_transport()->add_belt_velocities(1.1);
  const JobCost three = CostOf(s);
  EXPECT_DOUBLE_EQ(three.sphere_steps, 3 * one.sphere_steps);
  EXPECT_DOUBLE_EQ(three.simulated_seconds, 3 * one.simulated_seconds);
  EXPECT_EQ(three.peak_particles, one.peak_particles);  // points run one after another
  EXPECT_EQ(three.runs, 3);
  // The feed counts: five times the mass flow, about five times the particles.
  s.mutable_transport()->clear_belt_velocities();
  s.mutable_transport()->add_belt_velocities(1.1);
  s.mutable_transport()->set_mass_flows(0, 0.5);
  EXPECT_NEAR(static_cast<double>(CostOf(s).peak_particles), 5.0 * static_cast<double>(one.peak_particles), 5.0);
}

// A sweep is the sum of its points, each compiled as the sorting run it becomes.
TEST(JobCost, ASweepSumsItsPointsSortingRuns) {
  const v1::Scenario s = Load("small_sweep.json");
  JobCost sum;
  for (const SweepPoint& p : ExpandSweepPoints(s)) sum.Add(CostOf(SweepChildScenario(s, p)));
  const JobCost sweep = CostOf(s);
  EXPECT_DOUBLE_EQ(sweep.sphere_steps, sum.sphere_steps);
  EXPECT_DOUBLE_EQ(sweep.simulated_seconds, sum.simulated_seconds);
  EXPECT_EQ(sweep.runs, static_cast<int64_t>(ExpandSweepPoints(s).size()));
}

// A sweep whose base would not run is refused by its price, naming the point and the field,
// never priced to NaN: the fuzzer's find (a base with dem.time_step 0 cost NaN sphere-steps).
TEST(JobCost, ASweepWithAnInvalidBaseIsRefusedNotPricedToNaN) {
  v1::Scenario s = Load("study_sorting_step_check.json");
  s.mutable_sweep()->mutable_base()->mutable_dem()->set_time_step(0.0);
  JobCost cost;
  const Status st = EstimateJobCost(s, &cost);
  ASSERT_FALSE(st.ok()) << cost.ToString();
  EXPECT_NE(st.message().find("point 0"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("dem.time_step"), std::string::npos) << st.message();
}

// The static repose's lift takes its height over lift_speed: ten times slower, about ten
// times the lift's share of simulated time (the settle and rest times stay).
TEST(JobCost, AStaticReposeLiftTakesItsHeightOverItsSpeed) {
  v1::Scenario s = Load("calibration/small_static_repose.json");
  s.mutable_static_repose()->mutable_setup()->set_lift_speed(0.05);
  const JobCost fast = CostOf(s);
  s.mutable_static_repose()->mutable_setup()->set_lift_speed(0.005);
  const JobCost slow = CostOf(s);
  const double seeds = static_cast<double>(fast.runs);
  const double lift_fast = (slow.simulated_seconds - fast.simulated_seconds) / seeds / 9.0;  // height / 0.05
  EXPECT_GT(lift_fast, 0.0);
  EXPECT_NEAR(slow.simulated_seconds - fast.simulated_seconds, 9.0 * lift_fast * seeds, 1e-9);
  EXPECT_GT(slow.sphere_steps, fast.sphere_steps);
}

// A drum's spin-up is spin_up_revolutions turns at each speed: 60 / rpm s per turn.
TEST(JobCost, ADrumSpinsUpForItsTurnsAtEachSpeed) {
  v1::Scenario s = Load("calibration/small_rotating_drum.json");
  auto* d = s.mutable_rotating_drum()->mutable_setup();
  d->clear_speeds_rpm();
  d->add_speeds_rpm(10);
  d->set_spin_up_revolutions(0);
  const JobCost none = CostOf(s);
  d->set_spin_up_revolutions(1);
  const JobCost turn = CostOf(s);
  EXPECT_NEAR(turn.simulated_seconds - none.simulated_seconds, 6.0 * static_cast<double>(none.runs), 1e-9);
}

// A calibration spends up to its evaluation budget per stage: a larger budget costs more,
// by the budget difference times the stages' experiments.
TEST(JobCost, ACalibrationCountsItsWholeEvaluationBudget) {
  v1::Scenario s = Load("calibration/small_calibration.json");
  auto* search = s.mutable_calibration()->mutable_search();
  search->set_max_evaluations(10);
  const JobCost ten = CostOf(s);
  search->set_max_evaluations(20);
  const JobCost twenty = CostOf(s);
  EXPECT_GT(twenty.sphere_steps, 1.5 * ten.sphere_steps);
  EXPECT_LT(twenty.sphere_steps, 2.0 * ten.sphere_steps);  // the verification reruns do not double
}

// A convergence ladder costs every rung: one more rung, more sphere-steps.
TEST(JobCost, AConvergenceLadderCountsEveryRung) {
  v1::Scenario s = Load("convergence_collision.json");
  const JobCost base = CostOf(s);
  auto* c = s.mutable_convergence()->mutable_collision();
  const double last = c->steps_per_contact_size() > 0 ? c->steps_per_contact(c->steps_per_contact_size() - 1) : 320;
  c->add_steps_per_contact(2 * last);
  EXPECT_GT(CostOf(s).sphere_steps, base.sphere_steps);
  EXPECT_GT(CostOf(s).runs, base.runs);
}

// The 2D optimiser counts population x generations x flights: doubling the population
// doubles the GA's share.
TEST(JobCost, AnAdjustmentCountsItsGeneticAlgorithm) {
  v1::Scenario s = Load("small_adjustment.json");
  s.mutable_adjustment()->mutable_work_precision()->set_enabled(false);
  s.mutable_adjustment()->mutable_genetic_algorithm()->set_population(40);
  const JobCost forty = CostOf(s);
  s.mutable_adjustment()->mutable_genetic_algorithm()->set_population(80);
  EXPECT_DOUBLE_EQ(CostOf(s).flight_steps, 2 * forty.flight_steps);
  EXPECT_EQ(forty.sphere_steps, 0.0);
}

// The run kinds' table names every `run` case once.
TEST(RunKinds, EveryRunCaseHasOneRow) {
  const v1::Scenario empty;
  EXPECT_EQ(RunKindOf(empty), "");
  const google::protobuf::OneofDescriptor* run = v1::Scenario::descriptor()->FindOneofByName("run");
  ASSERT_NE(run, nullptr);
  EXPECT_EQ(run->field_count(), static_cast<int>(std::size(kRunKinds)));
  for (int i = 0; i < run->field_count(); ++i) {
    const auto rc = static_cast<v1::Scenario::RunCase>(run->field(i)->number());
    const RunKind* k = FindRunKind(rc);
    ASSERT_NE(k, nullptr) << run->field(i)->name();
    EXPECT_EQ(std::string(k->field), run->field(i)->name());
    EXPECT_EQ(FindRunKindByName(k->name), k);
  }
}

}  // namespace
}  // namespace sorter::scenario
