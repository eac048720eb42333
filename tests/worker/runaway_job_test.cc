// A scene job that diverges at run time (issue 5, run-time guards): the worker returns
// FAILED_PRECONDITION with the guard's message (simulated time, clump, cause), does not
// crash or hang, and runs the next job normally.
#include <gtest/gtest.h>

#include <string>

#include "tests/common/scenario_json.h"
#include "tests/common/temp_dir.h"
#include "scenario/compile.h"
#include "worker/job_runner.h"
#include "worker/runners.h"

namespace sorter::worker {
namespace {

v1::Scenario LoadScene(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/scenes/" + name);
}

// drop_cor.json's ball with seven more stacked above it, at 1.25 steps per contact time
// with the step check lowered to let it run: velocity Verlet on the contact springs is
// unstable (omega dt > 2), the column's energy grows every contact. (The scenario compiler
// refuses min_steps_per_contact below 5, on the server and the worker alike; the test runs
// the kind's converter and runner without it, as a scenario that slipped past validation
// would run, to show that the engine's guard is the last line of defence.)
v1::Scenario DivergingColumn() {
  v1::Scenario s = LoadScene("drop_cor.json");
  v1::SceneRun* scene = s.mutable_scene();
  scene->mutable_dem()->set_time_step(4e-4);
  scene->mutable_dem()->set_min_steps_per_contact(1.0);
  scene->set_duration(5.0);
  scene->mutable_outputs()->set_sample_interval(0.01);
  scene->mutable_particles(0)->mutable_position()->set_z(0.0051);
  for (int k = 1; k < 8; ++k) {
    v1::SceneParticle* p = scene->add_particles();
    *p = scene->particles(0);
    p->mutable_position()->set_z(0.0051 + k * 0.0102);
  }
  return s;
}

// The kind's converter and runner, without the compiler's validation.
Status RunUnvalidated(const v1::Scenario& s, const RunRequest& request, v1::Results* r) {
  const scenario::RunKind* kind = scenario::FindRunKind(s.run_case());
  scenario::CompiledScenario compiled;
  if (Status st = kind->compile(s, request.assets, &compiled); !st.ok()) return st;
  return FindRunner(*kind)(compiled.config, s, request, engine::NullObserver(), r);
}

TEST(RunawayJob, RefusedByTheCompilerAsByTheServer) {
  test_util::TempDir dir;
  v1::Results r;
  const Status st = RunScenario(DivergingColumn(), {"offline", dir.File("refused.h5"), 1}, engine::NullObserver(), &r);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument) << st.ToString();
  EXPECT_NE(st.message().find("spec.scenario.scene.dem.min_steps_per_contact"), std::string::npos) << st.message();
}

TEST(RunawayJob, FailsWithFailedPreconditionNamingTimeClumpAndCauseThenServesTheNextJob) {
  test_util::TempDir dir;
  v1::Results r;
  const Status st = RunUnvalidated(DivergingColumn(), {"offline", dir.File("blowup.h5"), 1}, &r);
  EXPECT_EQ(st.code(), Status::Code::kFailedPrecondition) << st.ToString();
  EXPECT_NE(st.message().find("t = "), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("clump "), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("too large for the contact stiffness"), std::string::npos) << st.message();
  // The worker keeps serving: the unchanged scene runs to completion right after.
  v1::Scenario ok = LoadScene("drop_cor.json");
  ok.mutable_scene()->set_duration(0.01);
  v1::Results r2;
  const Status st2 = RunScenario(ok, {"offline", dir.File("after.h5"), 1}, engine::NullObserver(), &r2);
  EXPECT_TRUE(st2.ok()) << st2.ToString();
}

}  // namespace
}  // namespace sorter::worker
