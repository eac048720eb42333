// Validation of the convergence run kind: the example scenarios pass, and each refusal
// names its field and the allowed range or rule.
#include "scenario/run_kinds.h"
#include "scenario/convergence_validation.h"

#include <gtest/gtest.h>

#include "scenario/scenario_validation.h"
#include "tests/common/scenario_json.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario Load(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SOURCE_DIR) + "/scenarios/" + name);
}

// The whole spec, so that the scenario-level rules (materials) count too.
std::string Check(const v1::Scenario& s) {
  v1::JobSpec spec;
  *spec.mutable_scenario() = s;
  return ValidateJobSpec(spec).message();
}

bool Has(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

constexpr const char* kP = "spec.scenario.convergence.";

TEST(ConvergenceValidationTest, ExampleScenariosPass) {
  for (const char* name : {"convergence_flight_2d.json", "convergence_ejection.json", "convergence_collision.json",
                           "convergence_sorting.json"}) {
    EXPECT_EQ(Check(Load(name)), "") << name;
  }
}

TEST(ConvergenceValidationTest, KindIsSupported) {
  EXPECT_EQ(RunKindOf(Load("convergence_collision.json")), "convergence");
}

TEST(ConvergenceValidationTest, SubjectIsRequired) {
  v1::Scenario s = Load("convergence_collision.json");
  s.mutable_convergence()->clear_collision();
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "subject: required")) << Check(s);
}

TEST(ConvergenceValidationTest, LadderSizeIsBounded) {
  v1::Scenario s = Load("convergence_flight_2d.json");
  auto* steps = s.mutable_convergence()->mutable_flight_2d()->mutable_time_steps();
  steps->Clear();
  steps->Add(1e-3);
  steps->Add(5e-4);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "flight_2d.time_steps: must hold 3 to 12 rungs, got 2")) << Check(s);
  for (int i = 0; i < 11; ++i) steps->Add(1e-5 / (i + 1));
  EXPECT_TRUE(Has(Check(s), "must hold 3 to 12 rungs, got 13")) << Check(s);
}

TEST(ConvergenceValidationTest, LadderMustRunCoarsestFirst) {
  v1::Scenario s = Load("convergence_flight_2d.json");
  auto* steps = s.mutable_convergence()->mutable_flight_2d()->mutable_time_steps();
  steps->Set(2, 5e-4);  // equal to the previous rung
  EXPECT_TRUE(Has(Check(s), std::string(kP) +
                                "flight_2d.time_steps[2]: must be strictly below the previous rung (coarsest first)"))
      << Check(s);
}

TEST(ConvergenceValidationTest, RungOutOfRangeNamesTheRange) {
  v1::Scenario s = Load("convergence_flight_2d.json");
  s.mutable_convergence()->mutable_flight_2d()->mutable_time_steps()->Set(0, 0.1);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "flight_2d.time_steps[0]: must be in [1e-07, 0.01]")) << Check(s);
}

TEST(ConvergenceValidationTest, UnknownOrRepeatedIntegrator) {
  v1::Scenario s = Load("convergence_flight_2d.json");
  s.mutable_convergence()->mutable_flight_2d()->add_integrators("leapfrog");
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "flight_2d.integrators[4]: must be one of forward_euler, heun, rk4, "
                                              "dopri45"))
      << Check(s);
  s.mutable_convergence()->mutable_flight_2d()->set_integrators(4, "rk4");
  EXPECT_TRUE(Has(Check(s), "flight_2d.integrators[4]: \"rk4\" repeats")) << Check(s);
}

TEST(ConvergenceValidationTest, Flight2DMaterialMustExist) {
  v1::Scenario s = Load("convergence_flight_2d.json");
  s.mutable_convergence()->mutable_flight_2d()->set_material("granite");
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "flight_2d.material: must name a scenario material")) << Check(s);
}

TEST(ConvergenceValidationTest, EjectionStepMustDivideTheFlightTime) {
  v1::Scenario s = Load("convergence_ejection.json");
  s.mutable_convergence()->mutable_ejection()->mutable_time_steps()->Set(1, 7e-6);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "ejection.time_steps[1]: must divide flight_time 0.06 s into whole "
                                              "steps"))
      << Check(s);
}

TEST(ConvergenceValidationTest, EjectionNeedsOneParticleAndNoFeed) {
  v1::Scenario s = Load("convergence_ejection.json");
  v1::SortingRun* base = s.mutable_convergence()->mutable_ejection()->mutable_base();
  *base->add_particles() = base->particles(0);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "ejection.base.particles: must hold exactly 1 particle")) << Check(s);
  base->mutable_particles()->RemoveLast();
  base->set_mass_flow(0.05);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "ejection.base.mass_flow: must be 0")) << Check(s);
  s.mutable_convergence()->mutable_ejection()->set_flight_time(2.0);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "ejection.flight_time: must be in (0, 1]")) << Check(s);
  s.mutable_convergence()->mutable_ejection()->set_reference_refinement(1);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "ejection.reference_refinement: must be in [2, 64]")) << Check(s);
}

TEST(ConvergenceValidationTest, CollisionRanges) {
  v1::Scenario s = Load("convergence_collision.json");
  v1::ConvergenceCollision* k = s.mutable_convergence()->mutable_collision();
  k->set_restitution(1.0);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "collision.restitution: must be in [0.05, 0.95]")) << Check(s);
  k->set_restitution(0.5);
  k->mutable_steps_per_contact()->Set(0, 1);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "collision.steps_per_contact[0]: must be in [2, 10000]")) << Check(s);
  k->mutable_steps_per_contact()->Set(0, 40);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "collision.steps_per_contact[1]: must be strictly above the previous "
                                              "rung"))
      << Check(s);
  k->mutable_steps_per_contact()->Set(0, 10);
  k->mutable_contact_models()->set_normal("hertz_mindlin_magic");
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "collision.contact_models.normal")) << Check(s);
}

TEST(ConvergenceValidationTest, SortingFinestFirstStepRespectsTheContactTime) {
  v1::Scenario s = Load("convergence_sorting.json");
  s.mutable_convergence()->mutable_sorting()->mutable_time_steps()->Set(0, 5e-5);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "sorting.time_steps[0]: must be at most "
                                              "base.dem.contact_time / min_steps_per_contact = 0.000025 s"))
      << Check(s);
}

TEST(ConvergenceValidationTest, SortingBaseIsCheckedAsASortingRun) {
  v1::Scenario s = Load("convergence_sorting.json");
  s.mutable_convergence()->mutable_sorting()->mutable_base()->set_duration(-1);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "sorting.base.duration")) << Check(s);
}

TEST(ConvergenceValidationTest, TimingRepeatsRange) {
  v1::Scenario s = Load("convergence_collision.json");
  s.mutable_convergence()->set_timing_repeats(21);
  EXPECT_TRUE(Has(Check(s), std::string(kP) + "timing_repeats: must be in [1, 20]")) << Check(s);
}

}  // namespace
}  // namespace sorter::server
