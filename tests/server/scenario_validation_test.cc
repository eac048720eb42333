#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "tests/server/test_server.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

using test::MinimalSpec;

// Expects INVALID_ARGUMENT whose message contains every one of `parts`.
void ExpectInvalid(const v1::JobSpec& spec, std::initializer_list<std::string> parts) {
  const Status s = ValidateJobSpec(spec);
  ASSERT_EQ(s.code(), Status::Code::kInvalidArgument) << s.ToString();
  for (const std::string& part : parts) EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
}

TEST(ScenarioValidation, MinimalAdjustmentPasses) {
  const Status s = ValidateJobSpec(MinimalSpec());
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(RunKindOf(MinimalSpec().scenario()), "adjustment");
}

TEST(ScenarioValidation, FullyPopulatedScenarioPasses) {
  v1::JobSpec spec = MinimalSpec();
  spec.set_priority(100);
  spec.set_label(std::string(200, 'x'));
  v1::Scenario* sc = spec.mutable_scenario();
  sc->set_seed(~uint64_t{0});
  sc->set_threads(256);
  sc->set_gravity(9.81);
  sc->mutable_sorter()->mutable_belt()->set_length(0.554);
  sc->mutable_sorter()->mutable_nozzle_bar()->set_nozzle_count(1024);
  sc->mutable_sorter()->mutable_nozzle_bar()->set_jet_angle_deg(-90);
  sc->mutable_sorter()->mutable_reject_container()->set_opening_length(0.1);
  sc->mutable_jet()->mutable_analytic_twin_jet()->set_ambient_pressure(101325);
  sc->mutable_air()->set_viscosity(1e-3);
  sc->mutable_sorting()->set_model(v1::SORTING_MODEL_TRACKING);
  v1::Material* m2 = sc->add_materials();
  *m2 = sc->materials(0);
  m2->set_name("granite-2_B");
  m2->set_particle_class(v1::PARTICLE_CLASS_ACCEPT);
  m2->set_mass_max(m2->mass_min());  // [mass_min, 1] includes mass_min
  m2->add_particle_velocity_curve()->set_belt_velocity(0.5);
  m2->add_particle_velocity_curve()->set_belt_velocity(1.5);
  v1::RepresentativeParticle* r = m2->add_representatives();
  r->set_mass(0.01);
  r->set_projection_area_min(1e-4);
  r->set_projection_area_max(1e-4);
  v1::AdjustmentRun* a = sc->mutable_adjustment();
  for (int i = 0; i < 200; ++i) a->add_belt_velocities(0.05 * (i + 1));
  a->mutable_integration()->set_integrator(v1::INTEGRATOR_DORMAND_PRINCE45);
  a->mutable_integration()->set_time_step(1e-7);
  a->mutable_genetic_algorithm()->set_min_generations(40);
  a->mutable_genetic_algorithm()->set_max_generations(40);
  a->set_opening_margin(0.0499);  // < 0.1 / 2
  a->mutable_delta_alpha_deg()->set_min(-40);
  a->mutable_delta_alpha_deg()->set_max(40);
  a->mutable_activation_duration()->set_min(1e-4);
  a->mutable_activation_duration()->set_max(0.03);
  a->mutable_work_precision()->set_material("granite-2_B");
  a->mutable_work_precision()->add_time_steps(1e-3);
  const Status s = ValidateJobSpec(spec);
  EXPECT_TRUE(s.ok()) << s.ToString();
}

TEST(ScenarioValidation, NegativeBeltVelocityNamesIndexAndRange) {
  v1::JobSpec spec = MinimalSpec();
  for (double v : {1.0, 1.2, 1.4, -1.0}) spec.mutable_scenario()->mutable_adjustment()->add_belt_velocities(v);
  const Status s = ValidateJobSpec(spec);
  EXPECT_EQ(s.message(), "spec.scenario.adjustment.belt_velocities[3]: must be in (0, 10] m/s, got -1");
}

TEST(ScenarioValidation, NonFiniteValuesFailEveryRange) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    v1::JobSpec spec = MinimalSpec();
    spec.mutable_scenario()->mutable_adjustment()->add_belt_velocities(bad);
    ExpectInvalid(spec, {"belt_velocities[0]", "(0, 10]"});
    v1::JobSpec spec2 = MinimalSpec();
    spec2.mutable_scenario()->mutable_materials(0)->set_mass_max(bad);
    ExpectInvalid(spec2, {"materials[0].mass_max"});
    v1::JobSpec spec3 = MinimalSpec();
    spec3.mutable_scenario()->set_gravity(bad);
    ExpectInvalid(spec3, {"spec.scenario.gravity: must be in (0, 100]"});
  }
}

TEST(ScenarioValidation, ZeroMass) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_mass_min(0);
  ExpectInvalid(spec, {"spec.scenario.materials[0].mass_min: must be in (0, 1] kg, got 0"});
}

TEST(ScenarioValidation, MassMaxBelowMassMin) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_mass_max(0.0005);
  ExpectInvalid(spec, {"spec.scenario.materials[0].mass_max: must be in [mass_min (0.001), 1] kg, got 0.0005"});
}

TEST(ScenarioValidation, MaterialsRequiredAndBounded) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->clear_materials();
  ExpectInvalid(spec, {"spec.scenario.materials: at least 1 material is required"});
  v1::JobSpec many = MinimalSpec();
  for (int i = 1; i < 17; ++i) {
    v1::Material* m = many.mutable_scenario()->add_materials();
    *m = many.scenario().materials(0);
    m->set_name("m" + std::to_string(i));
  }
  ExpectInvalid(many, {"spec.scenario.materials: at most 16 materials, got 17"});
}

TEST(ScenarioValidation, MaterialNames) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_name("bad name!");
  ExpectInvalid(spec, {"spec.scenario.materials[0].name: must match [A-Za-z0-9_-]{1,64}"});
  spec.mutable_scenario()->mutable_materials(0)->set_name(std::string(65, 'a'));
  ExpectInvalid(spec, {"materials[0].name"});
  spec.mutable_scenario()->mutable_materials(0)->set_name("");
  ExpectInvalid(spec, {"materials[0].name"});

  v1::JobSpec dup = MinimalSpec();
  *dup.mutable_scenario()->add_materials() = dup.scenario().materials(0);
  ExpectInvalid(dup, {"spec.scenario.materials[1].name: must be unique", "\"brick\""});
}

TEST(ScenarioValidation, ParticleClassRequired) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_particle_class(v1::PARTICLE_CLASS_UNSPECIFIED);
  ExpectInvalid(spec, {"spec.scenario.materials[0].particle_class: required; allowed: PARTICLE_CLASS_ACCEPT, "
                       "PARTICLE_CLASS_REJECT"});
}

TEST(ScenarioValidation, UnknownEnumValueFromTheWire) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_adjustment()->mutable_integration()->set_integrator(
      static_cast<v1::Integrator>(7));
  ExpectInvalid(spec, {"spec.scenario.adjustment.integration.integrator: unknown value 7; allowed: "
                       "INTEGRATOR_FORWARD_EULER, INTEGRATOR_HEUN, INTEGRATOR_RK4, INTEGRATOR_DORMAND_PRINCE45"});
  v1::JobSpec spec2 = MinimalSpec();
  spec2.mutable_scenario()->mutable_materials(0)->set_particle_class(static_cast<v1::ParticleClass>(-3));
  ExpectInvalid(spec2, {"particle_class: unknown value -3"});
  v1::JobSpec spec3 = MinimalSpec();
  spec3.mutable_scenario()->mutable_sorting()->set_valve_mode(static_cast<v1::ValveMode>(99));
  ExpectInvalid(spec3, {"spec.scenario.sorting.valve_mode: unknown value 99"});
}

TEST(ScenarioValidation, RunKindRequired) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->clear_run();
  ExpectInvalid(spec, {"spec.scenario.run: required; supported kinds: adjustment, transport, scene"});
  EXPECT_EQ(RunKindOf(spec.scenario()), "");
  v1::JobSpec none;
  ExpectInvalid(none, {"spec.scenario: required"});
}

TEST(ScenarioValidation, RepeatedFieldSizes) {
  v1::JobSpec spec = MinimalSpec();
  for (int i = 0; i < 201; ++i) spec.mutable_scenario()->mutable_adjustment()->add_belt_velocities(-1);
  // One message for the list, none per element.
  const Status s = ValidateJobSpec(spec);
  EXPECT_EQ(s.message(), "spec.scenario.adjustment.belt_velocities: at most 200 values, got 201");

  v1::JobSpec wp = MinimalSpec();
  v1::WorkPrecisionStudy* study = wp.mutable_scenario()->mutable_adjustment()->mutable_work_precision();
  for (int i = 0; i < 21; ++i) study->add_tolerances(1e-6);
  ExpectInvalid(wp, {"work_precision.tolerances: at most 20 values, got 21"});
  v1::JobSpec reps = MinimalSpec();
  for (int i = 0; i < 101; ++i) reps.mutable_scenario()->mutable_materials(0)->add_representatives();
  ExpectInvalid(reps, {"materials[0].representatives: at most 100"});
}

TEST(ScenarioValidation, OpeningMarginAgainstOpeningLength) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_adjustment()->set_opening_margin(0.0293);  // = 0.0586 / 2, excluded
  ExpectInvalid(spec, {"spec.scenario.adjustment.opening_margin: must be in [0, 0.0293)"});
  spec.mutable_scenario()->mutable_adjustment()->set_opening_margin(0.029);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());
  spec.mutable_scenario()->mutable_sorter()->mutable_reject_container()->set_opening_length(0.04);
  ExpectInvalid(spec, {"opening_margin: must be in [0, 0.02)"});
}

TEST(ScenarioValidation, JetSourceAndPairingEnumsAndTheAbsoluteReading) {
  v1::JobSpec spec = MinimalSpec();
  v1::AnalyticTwinJet* jet = spec.mutable_scenario()->mutable_jet()->mutable_analytic_twin_jet();
  jet->set_source(static_cast<v1::JetSource>(9));
  ExpectInvalid(spec, {"spec.scenario.jet.analytic_twin_jet.source: unknown value 9"});
  // Read as absolute, the default 1.5e5 Pa is above ambient (a 48.7 kPa drop): accepted...
  jet->set_source(v1::JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());
  // ...a supply below ambient has no drop to blow with.
  jet->set_supply_pressure_gauge(9e4);
  ExpectInvalid(spec, {"spec.scenario.jet.analytic_twin_jet.supply_pressure_gauge: JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE "
                       "reads it as the absolute supply pressure: 90000 Pa must exceed ambient_pressure (101325 Pa)"});
  jet->set_source(v1::JET_SOURCE_INCOMPRESSIBLE_GAUGE);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());
  spec.mutable_scenario()->mutable_adjustment()->set_representative_pairing(static_cast<v1::RepresentativePairing>(7));
  ExpectInvalid(spec, {"spec.scenario.adjustment.representative_pairing: unknown value 7"});
  spec.mutable_scenario()->mutable_adjustment()->set_representative_pairing(v1::REPRESENTATIVE_PAIRING_PHYSICAL);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());
}

TEST(ScenarioValidation, GenerationsOrder) {
  v1::JobSpec spec = MinimalSpec();
  v1::GeneticAlgorithm* ga = spec.mutable_scenario()->mutable_adjustment()->mutable_genetic_algorithm();
  ga->set_max_generations(20);  // below the default min_generations of 30
  ExpectInvalid(spec, {"genetic_algorithm.max_generations: must be in [min_generations (30), 10000], got 20"});
  ga->set_min_generations(10);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());
  ga->set_population(3);
  ExpectInvalid(spec, {"genetic_algorithm.population: must be in [4, 10000], got 3"});
}

TEST(ScenarioValidation, Ranges) {
  v1::JobSpec spec = MinimalSpec();
  v1::Range* r = spec.mutable_scenario()->mutable_adjustment()->mutable_delta_beta_deg();
  r->set_min(10);
  r->set_max(-10);
  ExpectInvalid(spec, {"spec.scenario.adjustment.delta_beta_deg: min must be <= max, got min 10, max -10"});
  r->set_max(1000);
  ExpectInvalid(spec, {"delta_beta_deg.max: must be in [-180, 180] deg, got 1000"});
  v1::JobSpec d = MinimalSpec();
  d.mutable_scenario()->mutable_adjustment()->mutable_activation_duration();  // present, both 0
  ExpectInvalid(d, {"activation_duration.min: must be in (0, 1] s, got 0"});
}

TEST(ScenarioValidation, SpecAndRequestFields) {
  v1::JobSpec spec = MinimalSpec();
  spec.set_priority(101);
  ExpectInvalid(spec, {"spec.priority: must be in [-100, 100], got 101"});
  spec.set_priority(-100);
  spec.set_label(std::string(201, 'x'));
  ExpectInvalid(spec, {"spec.label: at most 200 characters, got 201"});
  // Characters, not bytes: 200 two-byte characters pass.
  std::string umlauts;
  for (int i = 0; i < 200; ++i) umlauts += "\xC3\xA4";
  spec.set_label(umlauts);
  EXPECT_TRUE(ValidateJobSpec(spec).ok());

  v1::CreateJobRequest req;
  *req.mutable_spec() = MinimalSpec();
  req.set_request_id(std::string(129, 'r'));
  const Status s = ValidateCreateJobRequest(req);
  EXPECT_EQ(s.message(), "request_id: at most 128 characters, got 129");
  req.set_request_id(std::string(128, 'r'));
  EXPECT_TRUE(ValidateCreateJobRequest(req).ok());
}

TEST(ScenarioValidation, WorkPrecisionMaterialMustExist) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_adjustment()->mutable_work_precision()->set_material("granite");
  ExpectInvalid(spec, {"work_precision.material: must name a material of the scenario (brick), got \"granite\""});
}

TEST(ScenarioValidation, VelocityCurveAscending) {
  v1::JobSpec spec = MinimalSpec();
  v1::Material* m = spec.mutable_scenario()->mutable_materials(0);
  m->add_particle_velocity_curve()->set_belt_velocity(1.5);
  m->add_particle_velocity_curve()->set_belt_velocity(1.0);
  ExpectInvalid(spec, {"particle_velocity_curve[1].belt_velocity: points must be in ascending belt velocity"});
}

TEST(ScenarioValidation, ReportsAllViolationsJoined) {
  v1::JobSpec spec = MinimalSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_mass_min(-1);
  spec.mutable_scenario()->set_gravity(0);
  const Status s = ValidateJobSpec(spec);
  EXPECT_NE(s.message().find("mass_min"), std::string::npos);
  EXPECT_NE(s.message().find("; spec.scenario.gravity"), std::string::npos) << s.message();

  v1::JobSpec many = MinimalSpec();
  for (int i = 0; i < 50; ++i) many.mutable_scenario()->mutable_adjustment()->add_belt_velocities(-1);
  const Status s2 = ValidateJobSpec(many);
  EXPECT_NE(s2.message().find("; ... and 30 more"), std::string::npos) << s2.message();
}

// The example scenarios are what users copy: every one of them must pass.
TEST(ScenarioValidation, ExampleScenariosPass) {
  const std::filesystem::path dir = std::filesystem::path(SORTER_SOURCE_DIR) / "scenarios";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    v1::JobSpec spec;
    const auto parsed = google::protobuf::util::JsonStringToMessage(json, spec.mutable_scenario());
    ASSERT_TRUE(parsed.ok()) << entry.path() << ": " << parsed.ToString();
    const Status s = ValidateJobSpec(spec);
    EXPECT_TRUE(s.ok()) << entry.path() << ": " << s.ToString();
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace sorter::server
