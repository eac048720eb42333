#include "scenario/run_kinds.h"
#include "worker/job_runner.h"
#include "worker/runners.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/result_tables.h"
#include "worker/result_convert.h"
#include "scenario/compile.h"
#include "scenario/scenario_convert.h"

namespace sorter::worker {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario SmallScenario() {
  v1::Scenario s;
  s.set_seed(5);
  for (const char* name : {"a", "b"}) {
    auto* m = s.add_materials();
    m->set_name(name);
    m->set_particle_class(name[0] == 'a' ? v1::PARTICLE_CLASS_ACCEPT : v1::PARTICLE_CLASS_REJECT);
    m->set_mass_min(1.2e-5);
    m->set_mass_max(8e-4);
    m->set_projection_area_min(1.45e-5);
    m->set_projection_area_max(8.6e-5);
  }
  auto* a = s.mutable_adjustment();
  a->add_belt_velocities(1.1);
  a->add_belt_velocities(1.7);
  a->mutable_genetic_algorithm()->set_population(30);
  a->mutable_genetic_algorithm()->set_min_generations(3);
  a->mutable_genetic_algorithm()->set_max_generations(4);
  a->mutable_work_precision()->add_time_steps(1e-3);
  a->mutable_work_precision()->add_time_steps(5e-4);
  a->mutable_work_precision()->add_tolerances(1e-4);
  return s;
}

TEST(RunScenario, WritesAFileWhoseTablesEqualTheEngineResult) {
  const std::string path = (std::filesystem::temp_directory_path() / "sorter_job_runner_test.h5").string();
  v1::Results results;
  const Status s = RunScenario(SmallScenario(), {"jtest", path, 2}, engine::NullObserver(), &results);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  v1::Results read;
  std::string scenario_json;
  ASSERT_TRUE(storage::ReadResultFile(path, &read, &scenario_json).ok());
  EXPECT_EQ(read.job(), "jobs/jtest");
  EXPECT_NE(scenario_json.find("\"beltVelocities\""), std::string::npos);
  EXPECT_NE(scenario_json.find("\"JET_SOURCE_CHOKED_MOMENTUM\""), std::string::npos);  // effective scenario
  EXPECT_EQ(read.provenance().jet_source(), "choked_momentum");
  EXPECT_NEAR(read.provenance().jet_momentum_flux_per_outlet(), 0.44, 0.01);
  ASSERT_EQ(read.adjustment().rows_size(), 4);

  // The same config run directly gives bit-identical rows.
  engine::AdjustmentStudyConfig config;
  std::string error;
  ASSERT_TRUE(ToAdjustmentStudyConfig(SmallScenario(), &config, &error));
  config.threads = 1;
  engine::AdjustmentStudyResult direct;
  ASSERT_TRUE(engine::RunAdjustmentStudy(config, engine::NullObserver(), &direct).ok());
  for (int i = 0; i < 4; ++i) {
    const engine::AdjustmentRow back = FromAdjustmentRow(read.adjustment().rows(i));
    const engine::AdjustmentRow& e = direct.rows[static_cast<size_t>(i)];
    EXPECT_EQ(back.material, e.material);
    EXPECT_EQ(back.d_alpha_deg, e.d_alpha_deg);
    EXPECT_EQ(back.d_x_c, e.d_x_c);
    EXPECT_EQ(back.activation_duration, e.activation_duration);
    EXPECT_EQ(back.activation_x, e.activation_x);
    EXPECT_EQ(back.hits_timing, e.hits_timing);
    EXPECT_EQ(back.evaluations, e.evaluations);
  }
  EXPECT_EQ(read.adjustment().particles_size(), 12);  // 6 masses (each with two areas) per material
  EXPECT_EQ(read.adjustment().work_precision().rows_size(), 2 * 3 + 1);
  EXPECT_EQ(read.provenance().seed(), 5u);
  std::filesystem::remove(path);
}

TEST(RunScenario, InvalidEngineInputIsInvalidArgumentAndWritesNothing) {
  v1::Scenario s = SmallScenario();
  s.clear_materials();
  const std::string path = (std::filesystem::temp_directory_path() / "sorter_job_runner_bad.h5").string();
  v1::Results results;
  const Status st = RunScenario(s, {"jbad", path, 1}, engine::NullObserver(), &results);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The worker compiles with the server's compiler (scenario/compile.h): a scenario the
// server's CreateJob refuses is refused by the worker with the same field-path message,
// and nothing is written.
TEST(RunScenario, RefusesWhatTheServerRefusesWithTheSameMessage) {
  v1::Scenario s = SmallScenario();
  s.mutable_adjustment()->set_belt_velocities(1, -1.0);
  v1::CreateJobRequest request;
  *request.mutable_spec()->mutable_scenario() = s;
  CompiledScenario compiled;
  const Status server = CompileCreateJobRequest(request, AssetPolicy{}, &compiled);
  ASSERT_EQ(server.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(server.message().find("spec.scenario.adjustment.belt_velocities[1]"), std::string::npos)
      << server.message();
  const std::string path = (std::filesystem::temp_directory_path() / "sorter_job_runner_refused.h5").string();
  v1::Results results;
  const Status worker = RunScenario(s, {"jrefused", path, 1}, engine::NullObserver(), &results);
  EXPECT_EQ(worker.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(worker.message(), server.message());
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The runner column of the run-kind table: every kind that compiles to a run has a runner
// on the worker, and the kind without a run of its own (a sweep) has none.
TEST(RunnerTable, EveryKindThatCompilesToARunHasARunner) {
  for (const RunKind& kind : kRunKinds) {
    if (kind.compile != nullptr) {
      EXPECT_NE(FindRunner(kind), nullptr) << kind.name;
    } else {
      EXPECT_EQ(FindRunner(kind), nullptr) << kind.name;
    }
  }
}

TEST(RunScenario, ASweepDoesNotRunOnAWorker) {
  v1::Scenario s = SmallScenario();
  s.mutable_sweep();
  v1::Results results;
  const Status st = RunScenario(s, {"jsweep", "/nonexistent/x.h5", 1}, engine::NullObserver(), &results);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("spec.scenario.sweep: a sweep does not run on a worker"), std::string::npos)
      << st.message();
}

}  // namespace
}  // namespace sorter::worker
