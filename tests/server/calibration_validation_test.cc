// Validation of the calibration run kinds (server/calibration_validation.h): each refusal
// names the field path and the allowed range (the drum: the critical speed), and the
// example scenarios in scenarios/calibration and their effective forms (every default
// spelled out by the worker) pass.
#include "scenario/run_kinds.h"
#include "scenario/calibration_validation.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "scenario/scenario_validation.h"
#include "scenario/calibration_convert.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SOURCE_DIR) + "/scenarios/calibration/" + name);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << name;
  return s;
}

v1::JobSpec Spec(const v1::Scenario& scenario) {
  v1::JobSpec spec;
  *spec.mutable_scenario() = scenario;
  return spec;
}

void ExpectInvalid(const v1::Scenario& scenario, std::initializer_list<std::string> parts) {
  const Status s = ValidateJobSpec(Spec(scenario));
  ASSERT_EQ(s.code(), Status::Code::kInvalidArgument) << s.ToString();
  for (const std::string& part : parts) EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
}

void ExpectOk(const v1::Scenario& scenario) {
  const Status s = ValidateJobSpec(Spec(scenario));
  EXPECT_TRUE(s.ok()) << s.ToString();
}

TEST(CalibrationValidation, ExampleScenariosAndTheirEffectiveFormsPass) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SORTER_SOURCE_DIR) + "/scenarios/calibration")) {
    const std::string name = entry.path().filename().string();
    const v1::Scenario s = LoadScenario(name);
    SCOPED_TRACE(name);
    ExpectOk(s);
    std::string error;
    v1::Scenario effective;
    switch (s.run_case()) {
      case v1::Scenario::kStaticRepose: {
        engine::dem::StaticReposeConfig c;
        ASSERT_TRUE(scenario::ToStaticReposeConfig(s, &c, &error)) << error;
        effective = scenario::FromStaticReposeConfig(c, s);
        break;
      }
      case v1::Scenario::kRotatingDrum: {
        engine::dem::RotatingDrumConfig c;
        ASSERT_TRUE(scenario::ToRotatingDrumConfig(s, &c, &error)) << error;
        effective = scenario::FromRotatingDrumConfig(c, s);
        break;
      }
      case v1::Scenario::kPlateImpact: {
        engine::dem::PlateImpactConfig c;
        ASSERT_TRUE(scenario::ToPlateImpactConfig(s, &c, &error)) << error;
        effective = scenario::FromPlateImpactConfig(c, s);
        break;
      }
      case v1::Scenario::kCalibration: {
        scenario::CalibrationJobConfig c;
        ASSERT_TRUE(scenario::ToCalibrationJobConfig(s, &c, &error)) << error;
        effective = scenario::FromCalibrationJobConfig(c, s);
        break;
      }
      default: FAIL() << "not a calibration kind";
    }
    ExpectOk(effective);
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

TEST(CalibrationValidation, RunKindsAreNamed) {
  EXPECT_EQ(RunKindOf(LoadScenario("small_static_repose.json")), "static_repose");
  EXPECT_EQ(RunKindOf(LoadScenario("small_rotating_drum.json")), "rotating_drum");
  EXPECT_EQ(RunKindOf(LoadScenario("small_plate_impact.json")), "plate_impact");
  EXPECT_EQ(RunKindOf(LoadScenario("small_calibration.json")), "calibration");
}

TEST(CalibrationValidation, FillFractionOutsideZeroOneIsRefused) {
  for (double f : {0.0, 1.0, -0.2, 1.5}) {
    v1::Scenario s = LoadScenario("small_rotating_drum.json");
    s.mutable_rotating_drum()->mutable_setup()->set_fill_fraction(f);
    ExpectInvalid(s, {"spec.scenario.rotating_drum.setup.fill_fraction", "must be in (0, 1)"});
  }
  v1::Scenario s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_rotating_drum()->set_fill_fraction(1.0);
  ExpectInvalid(s, {"spec.scenario.calibration.rotating_drum.fill_fraction", "(0, 1)"});
}

TEST(CalibrationValidation, DrumSpeedAtOrPastCentrifugingNamesTheCriticalSpeed) {
  // R = 0.04 m, g = 9.81: n_c = 60/(2 pi) sqrt(9.81 / 0.04) = 149.55 rpm.
  v1::Scenario s = LoadScenario("small_rotating_drum.json");
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(1, 150.0);
  ExpectInvalid(s, {"spec.scenario.rotating_drum.setup.speeds_rpm[1]", "centrifuging", "149.55 rpm", "R = 0.04 m"});
  // Just below passes.
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(1, 149.0);
  ExpectOk(s);
  // The effective gravity counts: on a weaker planet the drum centrifuges earlier.
  s.set_gravity(4.0);  // n_c = 95.49 rpm
  ExpectInvalid(s, {"speeds_rpm[1]", "95.49 rpm", "g = 4 m/s^2"});
  // The default radius (0.05 m: 133.76 rpm) when none is given.
  s = LoadScenario("small_rotating_drum.json");
  s.mutable_rotating_drum()->mutable_setup()->clear_radius();
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(0, 140.0);
  ExpectInvalid(s, {"speeds_rpm[0]", "133.76 rpm", "R = 0.05 m"});
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(0, -1.0);
  ExpectInvalid(s, {"speeds_rpm[0]", "must be in [0.5, "});
  // The physical lower bound: a drum at 1e-9 rpm would spin up for 1.5e10 s.
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(0, 1e-9);
  ExpectInvalid(s, {"speeds_rpm[0]", "must be in [0.5, "});
  // Spin-up at the slowest speed is bounded: 10 turns at 1 rpm take 600 s.
  s.mutable_rotating_drum()->mutable_setup()->set_speeds_rpm(0, 1.0);
  s.mutable_rotating_drum()->mutable_setup()->set_spin_up_revolutions(10);
  ExpectInvalid(s, {"spin_up_revolutions: at most 300 s of spin-up at the slowest speed (1 rpm), got 600 s"});
}

TEST(CalibrationValidation, EmptyParameterRangeIsRefused) {
  v1::Scenario s = LoadScenario("small_calibration.json");
  v1::ParameterFit* f = s.mutable_calibration()->mutable_static_repose_fit(0);
  f->set_lo(0.5);
  f->set_hi(0.5);
  f->set_initial(0.5);
  ExpectInvalid(s, {"spec.scenario.calibration.static_repose_fit[0].hi", "range is empty",
                    "greater than lo (0.5)"});
  f->set_hi(0.3);
  ExpectInvalid(s, {"static_repose_fit[0].hi", "greater than lo (0.5), got 0.3"});
  // And outside the field's physical range: a COR above 1.
  v1::ParameterFit* cor = s.mutable_calibration()->mutable_plate_impact_fit(0);
  cor->set_hi(1.5);
  ExpectInvalid(s, {"spec.scenario.calibration.plate_impact_fit[0].hi", "must be in (0, 1]"});
}

TEST(CalibrationValidation, InitialOutsideRangeIsRefused) {
  v1::Scenario s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_rotating_drum_fit(0)->set_initial(1.2);
  ExpectInvalid(s, {"spec.scenario.calibration.rotating_drum_fit[0].initial", "must be in [0.2, 1]", "got 1.2"});
}

TEST(CalibrationValidation, UncertaintyAtOrBelowZeroIsRefused) {
  v1::Scenario s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_targets()->mutable_static_angle_deg()->set_uncertainty(0.0);
  ExpectInvalid(s, {"spec.scenario.calibration.targets.static_angle_deg.uncertainty", "must be in (0, "});
  s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_targets()->mutable_drum_angles_deg(0)->set_uncertainty(-1.0);
  ExpectInvalid(s, {"spec.scenario.calibration.targets.drum_angles_deg[0].uncertainty", "got -1"});
  s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_targets()->clear_plate_m2();
  ExpectInvalid(s, {"spec.scenario.calibration.targets.plate_m2", "required"});
}

TEST(CalibrationValidation, DrumTargetsMustMatchTheDrumSpeeds) {
  v1::Scenario s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_rotating_drum()->add_speeds_rpm(60.0);  // 2 speeds, 1 target
  ExpectInvalid(s, {"spec.scenario.calibration.targets.drum_angles_deg", "one target per drum speed",
                    "has 2 speeds, got 1 targets"});
  // Without speeds the default 10, 15, 20 rpm need three.
  s.mutable_calibration()->mutable_rotating_drum()->clear_speeds_rpm();
  ExpectInvalid(s, {"targets.drum_angles_deg", "has 3 speeds, got 1 targets"});
}

TEST(CalibrationValidation, OtherFieldsNameTheirPathAndRange) {
  v1::Scenario s = LoadScenario("small_static_repose.json");
  s.mutable_static_repose()->mutable_setup()->set_lift_speed(0.0);
  s.mutable_static_repose()->mutable_material()->set_sphere_radius(0.1);
  ExpectInvalid(s, {"spec.scenario.static_repose.setup.lift_speed: must be in [0.001, 1] m/s, got 0",
                    "spec.scenario.static_repose.material.sphere_radius: must be in [0.0005, 0.02] m"});
  s = LoadScenario("small_static_repose.json");
  s.mutable_static_repose()->mutable_setup()->set_floor_material("XX");
  ExpectInvalid(s, {"spec.scenario.static_repose.dem.pairs", "(SB, XX)", "the floor"});
  // A material of its own needs its pair with itself too (the pile is particles on particles).
  s = LoadScenario("small_static_repose.json");
  s.mutable_static_repose()->mutable_material()->set_pair_code("G");
  v1::MaterialPair* floor = s.mutable_static_repose()->mutable_dem()->add_pairs();
  floor->set_a("G");
  floor->set_b("SB");
  floor->set_restitution(0.2);
  v1::MaterialPair* wall = s.mutable_static_repose()->mutable_dem()->add_pairs();
  wall->set_a("G");
  wall->set_b("SW");
  wall->set_restitution(0.2);
  ExpectInvalid(s, {"spec.scenario.static_repose.dem.pairs", "(G, G)", "itself"});
  s = LoadScenario("small_plate_impact.json");
  s.mutable_plate_impact()->mutable_setup()->set_box_edges(2, 0.05);
  ExpectInvalid(s, {"spec.scenario.plate_impact.setup.box_edges[2]", "increase"});
  s = LoadScenario("small_plate_impact.json");
  s.mutable_plate_impact()->mutable_setup()->set_box_rim_z(0.0);
  ExpectInvalid(s, {"spec.scenario.plate_impact.setup.box_rim_z", "below the plate's lower edge"});
  s = LoadScenario("small_plate_impact.json");
  s.mutable_plate_impact()->mutable_material()->set_clump_library("gravel");
  ExpectInvalid(s, {"spec.scenario.plate_impact.material.clump_library", "brick, sand_lime_brick"});
  s = LoadScenario("small_calibration.json");
  s.mutable_calibration()->mutable_search()->set_max_evaluations(2);
  ExpectInvalid(s, {"spec.scenario.calibration.search.max_evaluations", "must be in [3, 1000]"});
}

}  // namespace
}  // namespace sorter::server
