// The scene run kind through the sorter-sim binary, as a user runs it: the drop test's
// rebound ratio against the COR and the incline's acceleration against g (sin - mu cos),
// both within 1 %, read from the JSON summary on stdout; a bad scene exits non-zero with
// the field and the safe step on stderr and writes no file.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "sorter/v1/results.pb.h"
#include "tests/common/temp_dir.h"

namespace sorter {
namespace {

constexpr double kG = 9.81;

// Runs a command, returns its exit status and stdout.
int Shell(const std::string& cmd, std::string* out) {
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out->append(buf, n);
  const int rc = ::pclose(p);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

v1::Results Sim(const std::string& scenario, const std::string& out) {
  std::string json;
  const std::string cmd = std::string(SORTER_SIM_PATH) + " run " + scenario + " --out " + out + " --quiet";
  EXPECT_EQ(Shell(cmd, &json), 0) << cmd;
  v1::Results r;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &r).ok()) << json.substr(0, 400);
  return r;
}

std::string Scene(const char* name) { return std::string(SORTER_SCENARIO_DIR) + "/scenes/" + name; }

TEST(SceneSimTest, DropTestReboundRatioIsTheCorWithinOnePercent) {
  test_util::TempDir dir;
  const v1::Results r = Sim(Scene("drop_cor.json"), dir.File("drop.h5"));
  ASSERT_EQ(r.scene().particles_size(), 1);
  const v1::SceneParticleRow& p = r.scene().particles(0);
  const double v_out = std::sqrt(p.velocity_z() * p.velocity_z() + 2 * kG * (p.position_z() - 0.005));
  EXPECT_NEAR(v_out / std::sqrt(2 * kG * 0.1), 0.5, 0.005);
  EXPECT_TRUE(std::filesystem::exists(dir.File("drop.h5")));
}

TEST(SceneSimTest, InclineAccelerationWithinOnePercent) {
  test_util::TempDir dir;
  const v1::Results r = Sim(Scene("incline_slide.json"), dir.File("incline.h5"));
  ASSERT_EQ(r.scene().particles_size(), 1);
  const double th = std::numbers::pi / 6, a = kG * (std::sin(th) - 0.1 * std::cos(th));
  const v1::SceneParticleRow& p = r.scene().particles(0);
  const double along = p.velocity_x() * std::cos(th) - p.velocity_z() * std::sin(th);
  EXPECT_NEAR(along / r.scene().simulated_time(), a, 0.01 * a);
}

TEST(SceneSimTest, TooLargeStepIsRefusedNamingTheSafeStep) {
  test_util::TempDir dir;
  std::ifstream in(Scene("incline_slide.json"));
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  const std::string key = "\"dem\": {";
  ASSERT_NE(json.find(key), std::string::npos);
  json.replace(json.find(key), key.size(), key + "\"timeStep\": 0.0001, ");
  std::ofstream(dir.File("bad.json")) << json;
  std::string err;
  const int rc = Shell(std::string(SORTER_SIM_PATH) + " run " + dir.File("bad.json") + " --out " + dir.File("bad.h5") +
                           " --quiet 2>&1",
                       &err);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("scenario.scene.dem.time_step"), std::string::npos) << err;
  EXPECT_NE(err.find("must be at most 0.000025 s"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.h5")));
}

}  // namespace
}  // namespace sorter
