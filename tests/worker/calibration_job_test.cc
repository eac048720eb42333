// The calibration run kinds through the worker (RunScenario on the small scenarios in
// scenarios/calibration): the HDF5 result file's tables read back with physical values,
// progress after every run, and the effective scenario in the file.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "storage/result_tables.h"
#include "tests/common/temp_dir.h"
#include "worker/job_runner.h"

namespace sorter::worker {
namespace {

v1::Scenario Load(const std::string& name) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/calibration/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok()) << name;
  return s;
}

class RecordingObserver : public engine::RunObserver {
 public:
  void OnProgress(const engine::RunProgress& p) override { progress.push_back(p); }
  std::vector<engine::RunProgress> progress;
};

// Runs the job into a fresh file and reads the file back.
v1::Results RunAndReadBack(const v1::Scenario& s, const test_util::TempDir& dir, RecordingObserver* observer,
                           std::string* scenario_json) {
  const std::string path = dir.File("result.h5");
  v1::Results direct;
  const Status run = RunScenario(s, {"job-1", path, 1}, *observer, &direct);
  EXPECT_TRUE(run.ok()) << run.ToString();
  v1::Results back;
  const Status read = storage::ReadResultFile(path, &back, scenario_json);
  EXPECT_TRUE(read.ok()) << read.ToString();
  EXPECT_EQ(back.job(), "jobs/job-1");
  return back;
}

TEST(CalibrationJobTest, StaticReposeTablesHoldAPhysicalPileAngle) {
  test_util::TempDir dir;
  RecordingObserver observer;
  std::string json;
  const v1::Results r = RunAndReadBack(Load("small_static_repose.json"), dir, &observer, &json);
  ASSERT_TRUE(r.has_static_repose());
  const v1::StaticReposeResult& x = r.static_repose();
  ASSERT_EQ(x.runs_size(), 1);
  const v1::StaticReposeRunRow& run = x.runs(0);
  EXPECT_EQ(run.seed(), 1u);
  // A pile of spheres with mu 0.5 and mu_r 0.1 stands (the trend test measures ~10 deg);
  // 0 would be a flat spread, above 60 no granular pile.
  EXPECT_TRUE(std::isfinite(run.angle_deg()));
  EXPECT_GT(run.angle_deg(), 3.0);
  EXPECT_LT(run.angle_deg(), 60.0);
  EXPECT_GT(run.foot_radius(), 0.0);
  EXPECT_GE(run.fit_points(), 3);
  EXPECT_GT(run.clumps(), 200);
  EXPECT_EQ(run.lost(), 0);
  EXPECT_GT(run.sphere_steps(), 0);
  ASSERT_GT(x.profile_size(), 3);
  for (const v1::StaticReposeProfileRow& p : x.profile()) EXPECT_GE(p.height(), 0.0);
  ASSERT_EQ(x.summary_size(), 1);
  EXPECT_EQ(x.summary(0).runs(), 1);
  EXPECT_DOUBLE_EQ(x.summary(0).mean_angle_deg(), run.angle_deg());
  EXPECT_EQ(x.summary(0).std_angle_deg(), 0.0);
  // One progress report per seed; the effective scenario spells the defaults out.
  ASSERT_EQ(observer.progress.size(), 1u);
  EXPECT_NE(observer.progress[0].detail.find("seed 1"), std::string::npos);
  EXPECT_NE(json.find("\"cylinderSphereRadius\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"fitInnerFraction\""), std::string::npos);
}

TEST(CalibrationJobTest, PlateImpactFractionsAccountForTheWholeDrop) {
  test_util::TempDir dir;
  RecordingObserver observer;
  std::string json;
  const v1::Results r = RunAndReadBack(Load("small_plate_impact.json"), dir, &observer, &json);
  ASSERT_TRUE(r.has_plate_impact());
  const v1::PlateImpactResult& x = r.plate_impact();
  ASSERT_EQ(x.runs_size(), 2);
  std::vector<double> m2;
  for (const v1::PlateImpactRunRow& run : x.runs()) {
    for (double f : {run.m1(), run.m2(), run.m3(), run.missed_fraction(), run.remaining_fraction()}) {
      EXPECT_GE(f, 0.0);
      EXPECT_LE(f, 1.0);
    }
    // Mass is conserved: every sphere is in a box, missed or still on the plate.
    EXPECT_NEAR(run.m1() + run.m2() + run.m3() + run.missed_fraction() + run.remaining_fraction(), 1.0, 1e-9);
    // Most of the drop is collected (the boxes were cut where the spheres land).
    EXPECT_GT(run.m1() + run.m2() + run.m3(), 0.5);
    EXPECT_GT(run.clumps(), 100);
    m2.push_back(run.m2());
  }
  EXPECT_EQ(x.runs(0).seed(), 1u);
  EXPECT_EQ(x.runs(1).seed(), 2u);
  ASSERT_EQ(x.summary_size(), 1);
  EXPECT_EQ(x.summary(0).runs(), 2);
  EXPECT_NEAR(x.summary(0).mean_m2(), 0.5 * (m2[0] + m2[1]), 1e-12);
  EXPECT_NEAR(x.summary(0).std_m2(), std::fabs(m2[0] - m2[1]) / std::sqrt(2.0), 1e-12);
  ASSERT_EQ(observer.progress.size(), 2u);
  EXPECT_DOUBLE_EQ(observer.progress[0].fraction, 0.5);
  EXPECT_NE(json.find("\"boxEdges\""), std::string::npos) << json;
}

TEST(CalibrationJobTest, WrongInputIsRefusedNamingTheField) {
  test_util::TempDir dir;
  v1::Scenario s = Load("small_plate_impact.json");
  s.mutable_plate_impact()->mutable_material()->set_clump_library("gravel");
  v1::Results r;
  const Status st = RunScenario(s, {"job-1", dir.File("x.h5"), 1}, engine::NullObserver(), &r);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("plate_impact.material.clump_library"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace sorter::worker
