#include "scenario/run_kinds.h"
#include "scenario/scenario_convert.h"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace sorter::worker {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario LoadSeedScenario() {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/seed_adjustment.json");
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &s);
  EXPECT_TRUE(status.ok()) << status.message();
  return s;
}

TEST(ScenarioConvert, SeedScenarioMapsOntoTheEngineConfig) {
  engine::AdjustmentStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToAdjustmentStudyConfig(LoadSeedScenario(), &c, &error)) << error;
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.materials[0].name, "brick");
  EXPECT_FALSE(c.materials[0].reject);
  EXPECT_TRUE(c.materials[1].reject);
  EXPECT_EQ(c.materials[1].mass_max, 5.4e-4);
  EXPECT_EQ(c.belt_velocities.size(), 11u);
  EXPECT_EQ(c.nozzle.jet_angle_deg, 29.6);
  EXPECT_EQ(c.reject.opening_angle_deg, 60.4);
  EXPECT_EQ(c.integration.integrator, engine::Integrator::kRungeKutta4);
  EXPECT_EQ(c.ga.population, 300);
  EXPECT_EQ(c.work_precision.material, "sand_lime_brick");
}

TEST(ScenarioConvert, AbsentFieldsTakeTheEngineDefaults) {
  v1::Scenario s;
  s.mutable_adjustment();
  auto* m = s.add_materials();
  m->set_name("x");
  m->set_mass_min(1e-5);
  m->set_mass_max(1e-4);
  m->set_projection_area_min(1e-5);
  m->set_projection_area_max(2e-5);
  engine::AdjustmentStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToAdjustmentStudyConfig(s, &c, &error));
  const engine::AdjustmentStudyConfig d = engine::DefaultAdjustmentStudyConfig();
  EXPECT_EQ(c.belt_velocities, d.belt_velocities);
  EXPECT_EQ(c.nozzle.x, d.nozzle.x);
  EXPECT_EQ(c.jet.spread_rate, d.jet.spread_rate);
  EXPECT_EQ(c.ga.max_generations, d.ga.max_generations);
  // The step: the engine's default rule (0 = DefaultTimeStep) resolved by the converter.
  EXPECT_EQ(c.integration.time_step, engine::DefaultTimeStep(c));
  EXPECT_EQ(d.integration.time_step, 0.0);
  EXPECT_EQ(c.materials[0].mass_count, 6);
  EXPECT_EQ(c.materials[0].pairing, engine::RepresentativePairing::kEnvelope);
  EXPECT_EQ(c.jet.source, d.jet.source);
}

TEST(ScenarioConvert, RoundTripThroughTheEffectiveScenarioIsLossless) {
  // proto -> config -> proto (all fields spelled out) -> config must give the same
  // config, and the second proto must equal the first spelled-out one.
  engine::AdjustmentStudyConfig a, b;
  std::string error;
  const v1::Scenario original = LoadSeedScenario();
  ASSERT_TRUE(ToAdjustmentStudyConfig(original, &a, &error));
  const v1::Scenario effective = FromAdjustmentStudyConfig(a, original);
  ASSERT_TRUE(ToAdjustmentStudyConfig(effective, &b, &error));
  const v1::Scenario again = FromAdjustmentStudyConfig(b, effective);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(effective, again));
  EXPECT_EQ(a.belt_velocities, b.belt_velocities);
  EXPECT_EQ(a.jet.exit_velocity, 0.0);  // derived from the pressures by the source...
  EXPECT_EQ(b.jet.exit_velocity, 0.0);  // ...which the effective scenario names, not the speed
  EXPECT_EQ(effective.jet().analytic_twin_jet().source(), v1::JET_SOURCE_CHOKED_MOMENTUM);
  // The step was not given: the converter chose the stable one for the envelope's lightest,
  // largest particle and spelled it out.
  EXPECT_LT(a.integration.time_step, 1e-3);
  EXPECT_EQ(effective.adjustment().integration().time_step(), a.integration.time_step);
  EXPECT_EQ(effective.adjustment().representative_pairing(), v1::REPRESENTATIVE_PAIRING_ENVELOPE);
  EXPECT_EQ(a.geometry_bounds.d_x_c.hi, b.geometry_bounds.d_x_c.hi);
  EXPECT_EQ(a.materials[1].area_orientation_ratio, b.materials[1].area_orientation_ratio);
  EXPECT_EQ(a.weights.crossing, b.weights.crossing);
  EXPECT_EQ(effective.adjustment().integration().integrator(), v1::INTEGRATOR_RK4);
}

TEST(ScenarioConvert, OtherRunKindsAreRefusedWithTheFieldNamed) {
  v1::Scenario s;
  engine::AdjustmentStudyConfig c;
  std::string error;
  EXPECT_FALSE(ToAdjustmentStudyConfig(s, &c, &error));
  EXPECT_NE(error.find("scenario.run"), std::string::npos);
  EXPECT_EQ(RunKindOf(s), "");
}

}  // namespace
}  // namespace sorter::worker
