#include "clients/sorterctl/scenario_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace sorter::cli {
namespace {

class ScenarioFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "sorterctl-test-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::filesystem::path dir_;
};

constexpr const char* kScenario = R"json({
  "name": "seed paper",
  "seed": "7",
  "sorter": {"belt": {"length": 0.554}, "nozzleBar": {"jetAngleDeg": 29.6}},
  "materials": [{"name": "brick", "particleClass": "PARTICLE_CLASS_REJECT", "mass_min": 1e-4, "massMax": 2e-4}],
  "adjustment": {"beltVelocities": [1.1, 1.3], "integration": {"integrator": "INTEGRATOR_RK4"}}
})json";

TEST_F(ScenarioFileTest, ReadsAScenario) {
  const std::string path = Write("scenario.json", kScenario);
  v1::JobSpec spec;
  std::string error;
  ASSERT_TRUE(ReadJobSpecFile(path, &spec, &error)) << error;
  EXPECT_EQ(spec.scenario().name(), "seed paper");
  EXPECT_EQ(spec.scenario().seed(), 7u);
  EXPECT_DOUBLE_EQ(spec.scenario().sorter().nozzle_bar().jet_angle_deg(), 29.6);
  ASSERT_EQ(spec.scenario().materials_size(), 1);
  EXPECT_EQ(spec.scenario().materials(0).particle_class(), v1::PARTICLE_CLASS_REJECT);
  EXPECT_DOUBLE_EQ(spec.scenario().materials(0).mass_min(), 1e-4);
  ASSERT_TRUE(spec.scenario().has_adjustment());
  EXPECT_EQ(spec.scenario().adjustment().belt_velocities_size(), 2);
  EXPECT_EQ(spec.priority(), 0);
  EXPECT_EQ(spec.label(), "");
}

TEST_F(ScenarioFileTest, ReadsAJobSpec) {
  const std::string path =
      Write("job.json", std::string(R"({"priority": 5, "label": "run A", "scenario": )") + kScenario + "}");
  v1::JobSpec spec;
  std::string error;
  ASSERT_TRUE(ReadJobSpecFile(path, &spec, &error)) << error;
  EXPECT_EQ(spec.priority(), 5);
  EXPECT_EQ(spec.label(), "run A");
  EXPECT_EQ(spec.scenario().name(), "seed paper");
  EXPECT_EQ(spec.scenario().adjustment().belt_velocities_size(), 2);
}

TEST_F(ScenarioFileTest, MalformedJsonNamesTheFile) {
  const std::string path = Write("broken.json", R"({"name": "x", "materials": [)");
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  EXPECT_GT(error.size(), path.size() + 2) << error;
}

TEST_F(ScenarioFileTest, UnknownScenarioFieldIsNamed) {
  const std::string path = Write("typo.json", R"({"name": "x", "sorter": {"belt": {"lenght": 0.5}}})");
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("lenght"), std::string::npos) << error;
}

TEST_F(ScenarioFileTest, UnknownJobSpecFieldIsNamed) {
  const std::string path = Write("typo_job.json", R"({"scenario": {"name": "x"}, "priorty": 3})");
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_NE(error.find("priorty"), std::string::npos) << error;
}

TEST_F(ScenarioFileTest, WrongTypeIsAnError) {
  const std::string path = Write("type.json", R"({"materials": [{"name": "brick", "massMin": "heavy"}]})");
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_NE(error.find("mass"), std::string::npos) << error;
}

TEST_F(ScenarioFileTest, EmptyFileIsAnError) {
  const std::string path = Write("empty.json", "  \n");
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST_F(ScenarioFileTest, MissingFileNamesThePath) {
  const std::string path = (dir_ / "missing.json").string();
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ReadJobSpecFile(path, &spec, &error));
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
}

TEST(ParseJobSpecJson, TopLevelArrayIsAnError) {
  v1::JobSpec spec;
  std::string error;
  EXPECT_FALSE(ParseJobSpecJson("[1, 2]", &spec, &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace sorter::cli
