// The convergence run kind through the worker (RunScenario on scenarios/convergence_*.json
// into a real HDF5 result file): the rows and orders read back, the effective scenario
// spells the ladder out, and bad input is refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "storage/result_tables.h"
#include "tests/common/scenario_json.h"
#include "tests/common/temp_dir.h"
#include "worker/job_runner.h"

namespace sorter::worker {
namespace {

v1::Scenario Load(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/" + name);
}

// Records the progress the job reports.
class CountingObserver : public engine::RunObserver {
 public:
  void OnProgress(const engine::RunProgress& p) override {
    ++calls;
    last_fraction = p.fraction;
  }
  int calls = 0;
  double last_fraction = -1;
};

TEST(ConvergenceJobTest, CollisionTableInTheResultFile) {
  test_util::TempDir dir;
  const v1::Scenario s = Load("convergence_collision.json");
  CountingObserver observer;
  v1::Results r;
  const Status st = RunScenario(s, {"offline", dir.File("c.h5"), 1}, observer, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(observer.calls, 6);  // one per rung
  v1::Results back;
  std::string json;
  ASSERT_TRUE(storage::ReadResultFile(dir.File("c.h5"), &back, &json).ok());
  const v1::ConvergenceResult& c = back.convergence();
  EXPECT_EQ(c.subject(), "collision");
  ASSERT_EQ(c.rows_size(), 6);
  EXPECT_TRUE(std::isnan(c.rows(0).observed_order()));
  for (int i = 0; i < c.rows_size(); ++i) {
    const v1::ConvergenceRow& row = c.rows(i);
    EXPECT_EQ(row.quantity(), "cor_sphere_sphere");
    EXPECT_DOUBLE_EQ(row.reference(), 0.5);
    EXPECT_NEAR(row.error(), std::abs(row.value() - 0.5), 1e-15);
    EXPECT_GT(row.wall_time_seconds(), 0.0);
    EXPECT_GT(row.steps(), 0);
    if (i > 0) {
      EXPECT_LT(row.time_step(), c.rows(i - 1).time_step());
      EXPECT_NEAR(row.observed_order(),
                  std::log(c.rows(i - 1).error() / row.error()) / std::log(c.rows(i - 1).time_step() / row.time_step()),
                  1e-9);
    }
  }
  EXPECT_LT(c.rows(5).error(), 0.01 * 0.5);  // 320 steps per contact: within 1 % of e
  ASSERT_EQ(c.orders_size(), 1);
  EXPECT_FALSE(c.orders(0).smooth());
  EXPECT_EQ(c.orders(0).rows_fitted(), 6);
  // The effective scenario names the kind's defaults.
  EXPECT_NE(json.find("\"timingRepeats\": 3"), std::string::npos) << json;
}

TEST(ConvergenceJobTest, Flight2DOrdersFromTheResultFile) {
  test_util::TempDir dir;
  v1::Results r;
  const Status st = RunScenario(Load("convergence_flight_2d.json"), {"offline", dir.File("f.h5"), 1},
                                engine::NullObserver(), &r);
  ASSERT_TRUE(st.ok()) << st.message();
  v1::Results back;
  ASSERT_TRUE(storage::ReadResultFile(dir.File("f.h5"), &back).ok());
  std::map<std::string, const v1::ConvergenceOrderRow*> order;
  for (const v1::ConvergenceOrderRow& o : back.convergence().orders()) order[o.integrator()] = &o;
  ASSERT_EQ(order.size(), 4u);
  // As the engine test: RK4 within 0.5 of 4, Heun within 0.3 of 2 (smooth flight).
  EXPECT_NEAR(order["rk4"]->fitted_order(), 4.0, 0.5);
  EXPECT_NEAR(order["heun"]->fitted_order(), 2.0, 0.3);
  EXPECT_EQ(back.convergence().rows_size(), 3 * 6 + 5);
}

TEST(ConvergenceJobTest, BadLadderIsRefusedNamingTheField) {
  test_util::TempDir dir;
  v1::Scenario s = Load("convergence_ejection.json");
  s.mutable_convergence()->mutable_ejection()->mutable_time_steps()->Set(1, 7e-6);
  v1::Results r;
  const Status st = RunScenario(s, {"offline", dir.File("e.h5"), 1}, engine::NullObserver(), &r);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("time_steps"), std::string::npos) << st.message();
  EXPECT_FALSE(std::filesystem::exists(dir.File("e.h5")));
}

}  // namespace
}  // namespace sorter::worker
