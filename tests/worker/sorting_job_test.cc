// The sorting run kind through the worker (RunScenario, a real engine run of one particle,
// about a second): the result file holds the tables and the nozzle log, published under
// its final name with no staging file left; the log agrees with the fates table; the
// effective scenario is in the file; progress details carry the partial rates.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <vector>

#include "storage/nozzle_log_file.h"
#include "storage/result_tables.h"
#include "tests/common/temp_dir.h"
#include "worker/job_runner.h"

namespace sorter::worker {
namespace {

class RecordingObserver : public engine::RunObserver {
 public:
  void OnProgress(const engine::RunProgress& p) override {
    std::lock_guard<std::mutex> lock(mu_);
    details_.push_back(p.detail);
  }
  std::vector<std::string> details() {
    std::lock_guard<std::mutex> lock(mu_);
    return details_;
  }

 private:
  std::mutex mu_;
  std::vector<std::string> details_;
};

// One sand-lime brick (reject) dropped onto the belt 6 cm before the edge, under the
// middle of nozzle 16; line scan at the belt velocity; the arrangement optimised by a
// small GA at t = 0 (no warm-up: no crossings, so at the belt velocity).
v1::Scenario OneParticle() {
  v1::Scenario s;
  s.set_seed(3);
  for (const char* name : {"brick", "sand_lime_brick"}) {
    v1::Material* m = s.add_materials();
    m->set_name(name);
    m->set_particle_class(std::string(name) == "brick" ? v1::PARTICLE_CLASS_ACCEPT : v1::PARTICLE_CLASS_REJECT);
    m->set_mass_min(1.2e-5);
    m->set_mass_max(8e-4);
    m->set_projection_area_min(1.45e-5);
    m->set_projection_area_max(8.6e-5);
  }
  s.mutable_sorting()->set_model(v1::SORTING_MODEL_LINE_SCAN);
  s.mutable_sorting()->set_valve_mode(v1::VALVE_MODE_INSTANTANEOUS);
  v1::SortingRun* r = s.mutable_sorting_run();
  r->set_belt_velocity(1.1);
  r->set_mass_flow(0);
  r->set_duration(0.45);
  r->set_warmup(0);
  r->mutable_dem()->set_time_step(2.5e-5);
  r->mutable_detection()->set_mean_particle_velocity(1.1);
  r->mutable_adjustment()->set_population(40);
  r->mutable_adjustment()->set_max_generations(12);
  v1::SortingParticle* p = r->add_particles();
  p->set_material("sand_lime_brick");
  p->set_template_index(5);
  p->mutable_position()->set_x(-0.06);
  p->mutable_position()->set_y(0.0725);
  p->mutable_position()->set_z(0.01);
  p->mutable_velocity()->set_x(1.1);
  return s;
}

TEST(SortingJobTest, ResultFileHoldsTablesAndTheNozzleLog) {
  test_util::TempDir dir;
  const std::string path = dir.File("one.h5");
  RecordingObserver observer;
  v1::Results results;
  const Status s = RunScenario(OneParticle(), {"offline", path, 1}, observer, &results);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(results.result_file(), "one.h5");
  EXPECT_FALSE(std::filesystem::exists(path + ".staged"));
  EXPECT_FALSE(std::filesystem::exists(path + ".staged.tmp"));

  v1::Results back;
  std::string json;
  ASSERT_TRUE(storage::ReadResultFile(path, &back, &json).ok());
  ASSERT_TRUE(back.has_sorting());
  const v1::SortingResult& so = back.sorting();
  ASSERT_EQ(so.summary_size(), 1);
  EXPECT_EQ(so.summary(0).model(), "line_scan");
  EXPECT_EQ(so.summary(0).valve_mode(), "instantaneous");
  EXPECT_TRUE(so.summary(0).arrangement_optimised());
  EXPECT_EQ(so.summary(0).inserted(), 1);
  ASSERT_EQ(so.fates_size(), 1);
  const v1::ParticleFateRow& fate = so.fates(0);
  EXPECT_EQ(fate.material(), "sand_lime_brick");
  EXPECT_TRUE(fate.reject());
  EXPECT_TRUE(fate.detected());
  // A detected reject particle is commanded (1 to 3 nozzles), and every command is a log row.
  EXPECT_GE(fate.commands(), 1);
  EXPECT_LE(fate.commands(), 3);
  EXPECT_EQ(so.nozzle_log_rows(), fate.commands());
  EXPECT_EQ(so.nozzle_log_rows(), results.sorting().nozzle_log_rows());

  storage::NozzleLogReader log;
  ASSERT_TRUE(log.Open(path).ok());
  ASSERT_EQ(log.rows(), so.nozzle_log_rows());
  storage::NozzleLogRows rows;
  int64_t next = 0;
  ASSERT_TRUE(log.Read(0, 100, -1, &rows, &next).ok());
  for (const v1::NozzleLogRow& row : rows) {
    EXPECT_EQ(row.particle(), fate.particle());
    // Nozzle 16 spans y 0.07..0.075 m (the bar runs from -0.01 m): its nozzles are there or next to it.
    EXPECT_GE(row.nozzle(), 15);
    EXPECT_LE(row.nozzle(), 17);
    EXPECT_LT(row.requested_start(), row.requested_end());
  }

  // The effective scenario: every default spelled out, the optimiser's settings kept.
  v1::Scenario effective;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &effective).ok());
  EXPECT_EQ(effective.sorting_run().arrangement(), v1::ARRANGEMENT_MODE_OPTIMISE);
  EXPECT_EQ(effective.sorting_run().adjustment().population(), 40u);
  EXPECT_TRUE(effective.sorting_run().detection().has_frame_rate());
  EXPECT_EQ(effective.threads(), 1u);

  // Progress: the run's time, then the partial rate once the particle has its fate.
  const std::vector<std::string> details = observer.details();
  ASSERT_FALSE(details.empty());
  EXPECT_EQ(details.front().rfind("t=", 0), 0u) << details.front();
  if (fate.fate() != "in_flight") {
    bool rate_seen = false;
    for (const std::string& d : details) rate_seen = rate_seen || d.find(" TNR ") != std::string::npos;
    EXPECT_TRUE(rate_seen) << details.back();
  }
}

TEST(SortingJobTest, EngineRefusalIsInvalidArgumentAndWritesNothing) {
  test_util::TempDir dir;
  v1::Scenario s = OneParticle();
  s.mutable_sorting_run()->mutable_particles(0)->set_template_index(99);  // sand-lime brick has 14
  v1::Results results;
  const Status st = RunScenario(s, {"offline", dir.File("bad.h5"), 1}, engine::NullObserver(), &results);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument) << st.ToString();
  EXPECT_NE(st.message().find("template_index"), std::string::npos) << st.message();
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace sorter::worker
