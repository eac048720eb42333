// The scene run kind through the worker (RunScenario on the files in scenarios/scenes):
// the result file's tables against exact physics, snapshots in the result file with an
// XDMF index, and the refusals of bad input (naming the field, nothing written).
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "scenario/run_kinds.h"
#include "storage/result_tables.h"
#include "storage/snapshot_file.h"
#include "tests/common/temp_dir.h"
#include "worker/job_runner.h"
#include "scenario/scene_convert.h"

namespace sorter::worker {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

constexpr double kG = 9.81;

v1::Scenario Load(const std::string& name) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/scenes/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok()) << name;
  return s;
}

Status RunJob(const v1::Scenario& s, const std::string& out, v1::Results* results) {
  return RunScenario(s, {"offline", out, 1}, engine::NullObserver(), results);
}

TEST(SceneJobTest, DropTestReboundRatioIsTheCor) {
  test_util::TempDir dir;
  v1::Results r;
  ASSERT_TRUE(RunJob(Load("drop_cor.json"), dir.File("drop.h5"), &r).ok());
  v1::Results back;
  ASSERT_TRUE(storage::ReadResultFile(dir.File("drop.h5"), &back).ok());
  ASSERT_EQ(back.scene().particles_size(), 1);
  const v1::SceneParticleRow& p = back.scene().particles(0);
  const double r0 = 0.005, gap = 0.1, e = 0.5;
  const double v_out = std::sqrt(p.velocity_z() * p.velocity_z() + 2 * kG * (p.position_z() - r0));
  EXPECT_NEAR(v_out / std::sqrt(2 * kG * gap), e, 0.01 * e);
  EXPECT_EQ(back.scene().samples_size(), 201);
  EXPECT_EQ(back.scene().steps(), 200000);
}

TEST(SceneJobTest, InclineSlideAcceleration) {
  test_util::TempDir dir;
  v1::Results r;
  ASSERT_TRUE(RunJob(Load("incline_slide.json"), dir.File("incline.h5"), &r).ok());
  const double th = 30.0 * std::numbers::pi / 180.0, mu = 0.1, a = kG * (std::sin(th) - mu * std::cos(th));
  const v1::SceneParticleRow& p = r.scene().particles(0);
  const double along = p.velocity_x() * std::cos(th) - p.velocity_z() * std::sin(th);
  EXPECT_NEAR(along / r.scene().simulated_time(), a, 0.01 * a);
}

TEST(SceneJobTest, BoxPourCarriesSnapshotsAndAnXdmfIndex) {
  test_util::TempDir dir;
  const std::string out = dir.File("pour.h5");
  v1::Results r;
  ASSERT_TRUE(RunJob(Load("box_pour.json"), out, &r).ok());
  EXPECT_EQ(r.result_file(), "pour.h5");
  EXPECT_EQ(r.scene().snapshot_frames(), 26);
  EXPECT_EQ(r.scene().particles_size(), 27);
  std::vector<storage::SnapshotFrameInfo> frames;
  ASSERT_TRUE(storage::ListSnapshotFrames(out, &frames, nullptr).ok());
  ASSERT_EQ(frames.size(), 26u);
  EXPECT_EQ(frames.back().spheres, 27u * 4u);  // brick_c0_s0 has 4 spheres
  EXPECT_TRUE(std::filesystem::exists(dir.File("pour.particles.xdmf")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("pour.particles.h5"))) << "the sidecar is merged and removed";
  EXPECT_FALSE(std::filesystem::exists(out + ".staged"));
  // Every clump comes to rest inside the box (half width 25 mm).
  for (const v1::SceneParticleRow& p : r.scene().particles()) {
    EXPECT_LT(std::abs(p.position_x()), 0.025);
    EXPECT_LT(std::abs(p.position_y()), 0.025);
    EXPECT_GT(p.position_z(), 0.0);
  }
  EXPECT_LT(r.scene().samples().rbegin()->kinetic_energy(), 1e-6);
}

TEST(SceneJobTest, EffectiveScenarioMapsBackToTheSameRun) {
  const v1::Scenario in = Load("box_pour.json");
  engine::dem::SceneRunConfig a, b;
  std::string error;
  ASSERT_TRUE(ToSceneRunConfig(in, &a, &error)) << error;
  const v1::Scenario effective = FromSceneRunConfig(a, in);
  EXPECT_TRUE(effective.scene().has_gravity());
  EXPECT_DOUBLE_EQ(effective.scene().shapes(0).density(), 2541.0);
  EXPECT_GT(effective.scene().dem().pairs_size(), 0);
  ASSERT_TRUE(ToSceneRunConfig(effective, &b, &error)) << error;
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.sample_interval, b.sample_interval);
  EXPECT_EQ(a.snapshot_interval, b.snapshot_interval);
  EXPECT_EQ(a.dem.time_step, b.dem.time_step);
  EXPECT_EQ(a.shapes[0].density, b.shapes[0].density);
  EXPECT_EQ(a.particles[5].orientation.coeffs(), b.particles[5].orientation.coeffs());
  EXPECT_EQ(a.boxes.size(), b.boxes.size());
}

// Refused before anything runs: an InvalidArgument (or FailedPrecondition for the step)
// naming the field, and no result file.
void ExpectRefused(const v1::Scenario& s, Status::Code code, const std::string& needle) {
  test_util::TempDir dir;
  v1::Results r;
  const Status st = RunJob(s, dir.File("x.h5"), &r);
  EXPECT_EQ(st.code(), code) << st.ToString();
  EXPECT_NE(st.message().find(needle), std::string::npos) << st.message();
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SceneJobTest, RefusesTooLargeStep) {
  v1::Scenario s = Load("incline_slide.json");
  s.mutable_scene()->mutable_dem()->set_time_step(1e-4);
  // The compiler refuses it as the server would (the engine's own step check, a
  // FailedPrecondition, is the guard behind it).
  ExpectRefused(s, Status::Code::kInvalidArgument,
                "spec.scenario.scene.dem.time_step: too large for the contact time 0.0005 s: must be at most "
                "0.000025 s");
}

TEST(SceneJobTest, RefusesOverlappingParticles) {
  v1::Scenario s = Load("drop_cor.json");
  v1::SceneParticle* q = s.mutable_scene()->add_particles();
  *q = s.scene().particles(0);
  q->mutable_position()->set_x(0.009);
  ExpectRefused(s, Status::Code::kInvalidArgument, "scene.particles[1]: clump at (0.009, 0, 0.105) m overlaps clump 0");
}

TEST(SceneJobTest, RefusesUnknownLibraryTemplate) {
  v1::Scenario s = Load("box_pour.json");
  s.mutable_scene()->mutable_shapes(0)->set_library_template("brick:brick_c9_s9");
  ExpectRefused(s, Status::Code::kInvalidArgument, "scenario.scene.shapes[0].library_template: unknown template");
}

TEST(SceneJobTest, RefusesBadStl) {
  v1::Scenario s = Load("drop_cor.json");
  v1::SceneMesh* m = s.mutable_scene()->add_meshes();
  m->mutable_wall()->set_material("W");
  m->set_allow_open(true);
  m->set_stl_text(
      "solid ramp\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 2 0 0\n"
      "  endloop\n endfacet\nendsolid ramp\n");
  ExpectRefused(s, Status::Code::kInvalidArgument, "scenario.scene.meshes[0].stl_text: ");
  ExpectRefused(s, Status::Code::kInvalidArgument, "is degenerate");
  m->set_allow_open(false);
  m->set_stl_text(
      "solid ramp\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 -1\n   vertex 1 0 -1\n   vertex 0 1 -1\n"
      "  endloop\n endfacet\nendsolid ramp\n");
  ExpectRefused(s, Status::Code::kInvalidArgument, "mesh is open but must be closed");
  m->set_allow_open(true);  // the same open triangle as a ramp is fine
  test_util::TempDir dir;
  v1::Results r;
  EXPECT_TRUE(RunJob(s, dir.File("ok.h5"), &r).ok());
}

TEST(SceneJobTest, RefusesMissingMaterialPair) {
  v1::Scenario s = Load("drop_cor.json");
  s.mutable_scene()->mutable_plates(0)->mutable_wall()->set_material("GLASS");
  ExpectRefused(s, Status::Code::kInvalidArgument, "GLASS");
}

}  // namespace
}  // namespace sorter::worker
