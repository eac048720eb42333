// Validation of the scene run kind: the example scenes pass, and each refusal names its
// field (the step with the safe step, a missing pair, a bad shape source or reference).
#include "scenario/run_kinds.h"
#include "scenario/scene_validation.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario Load(const std::string& name) {
  std::ifstream in(std::string(SORTER_SOURCE_DIR) + "/scenarios/scenes/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok()) << name;
  return s;
}

std::string Check(const v1::Scenario& s) {
  Checker c;
  CheckScene(c, "spec.scenario.scene", s.scene(), s);
  return c.Result().message();
}

TEST(SceneValidationTest, ExampleScenesPass) {
  for (const char* name : {"drop_cor.json", "incline_slide.json", "box_pour.json"}) {
    EXPECT_EQ(Check(Load(name)), "") << name;
  }
}

TEST(SceneValidationTest, StepTooLargeNamesTheSafeStep) {
  v1::Scenario s = Load("incline_slide.json");
  s.mutable_scene()->mutable_dem()->set_time_step(1e-4);
  EXPECT_NE(Check(s).find("spec.scenario.scene.dem.time_step: too large for the contact time 0.0005 s: must be at "
                          "most 0.000025 s"),
            std::string::npos)
      << Check(s);
}

TEST(SceneValidationTest, MissingPairIsNamed) {
  v1::Scenario s = Load("drop_cor.json");
  s.mutable_scene()->mutable_plates(0)->mutable_wall()->set_material("GLASS");
  EXPECT_NE(Check(s).find("spec.scenario.scene.dem.pairs: no pair (P, GLASS)"), std::string::npos) << Check(s);
  // Seed Tab. 1 covers brick on sorter wall without any dem.pairs.
  EXPECT_EQ(Check(Load("box_pour.json")), "");
  v1::Scenario b = Load("box_pour.json");
  b.mutable_scene()->mutable_boxes(0)->mutable_wall()->set_material("CB");
  EXPECT_EQ(Check(b), "");
  b.mutable_scene()->mutable_boxes(0)->mutable_wall()->set_material("B");  // B-B exists too
  EXPECT_EQ(Check(b), "");
  b.mutable_scene()->mutable_shapes(0)->set_material("X");
  EXPECT_NE(Check(b).find("no pair (X, X)"), std::string::npos) << Check(b);
}

TEST(SceneValidationTest, ShapesAndReferences) {
  v1::Scenario s = Load("box_pour.json");
  s.mutable_scene()->mutable_shapes(0)->set_library_template("marble:m1");
  EXPECT_NE(Check(s).find("shapes[0].library_template: unknown clump library \"marble\"; built-in: brick"),
            std::string::npos)
      << Check(s);
  s.mutable_scene()->mutable_shapes(0)->set_library_template("brick_c0_s0");
  EXPECT_NE(Check(s).find("must be \"<library>:<template>\""), std::string::npos) << Check(s);
  s = Load("drop_cor.json");
  s.mutable_scene()->mutable_shapes(0)->set_library_template("brick:brick_c0_s0");
  EXPECT_NE(Check(s).find("shapes[0]: give exactly one of spheres and library_template"), std::string::npos);
  s = Load("drop_cor.json");
  s.mutable_scene()->mutable_shapes(0)->clear_density();
  EXPECT_NE(Check(s).find("shapes[0].density: required"), std::string::npos);
  s = Load("drop_cor.json");
  s.mutable_scene()->mutable_particles(0)->set_shape("cube");
  EXPECT_NE(Check(s).find("particles[0].shape: no shape named \"cube\""), std::string::npos);
  s.mutable_scene()->clear_particles();
  EXPECT_NE(Check(s).find("particles: at least 1 particle is required"), std::string::npos);
}

TEST(SceneValidationTest, RangesAndSizes) {
  v1::Scenario s = Load("drop_cor.json");
  s.mutable_scene()->clear_duration();
  EXPECT_NE(Check(s).find("scene.duration: required"), std::string::npos);
  s.mutable_scene()->set_duration(200);  // 2e8 steps of 1e-6 s
  EXPECT_NE(Check(s).find("scene.duration: must be in (0, 100]"), std::string::npos) << Check(s);
  s.mutable_scene()->set_duration(0.2);
  s.mutable_scene()->mutable_outputs()->set_snapshot_interval(1e-7);
  EXPECT_NE(Check(s).find("outputs.snapshot_interval: must be in [dem.time_step (1e-06), 0.2]"), std::string::npos)
      << Check(s);
  s.mutable_scene()->mutable_outputs()->set_snapshot_interval(1e-5);
  EXPECT_NE(Check(s).find("at most 10000 frames, got 20000"), std::string::npos) << Check(s);
  s = Load("drop_cor.json");
  s.mutable_scene()->mutable_plates(0)->set_half_u(0);
  s.mutable_scene()->mutable_gravity()->set_z(-200);
  const std::string m = Check(s);
  EXPECT_NE(m.find("plates[0].half_u: must be in (0, 100]"), std::string::npos) << m;
  EXPECT_NE(m.find("scene.gravity: length must be at most 100 m/s^2"), std::string::npos) << m;
  s = Load("drop_cor.json");
  s.mutable_scene()->add_meshes()->mutable_wall()->set_material("W");
  EXPECT_NE(Check(s).find("meshes[0]: give stl_text, stl_asset or stl_path"), std::string::npos) << Check(s);
}

}  // namespace
}  // namespace sorter::server
