// The work-precision table's arithmetic: successive and fitted orders on made-up errors
// of known order, the floor, and the grouping by quantity and integrator.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/runs/convergence/observed_order.h"

namespace sorter::engine::convergence {
namespace {

ConvergenceRow Row(const char* quantity, const char* integrator, double h, double error) {
  ConvergenceRow r;
  r.subject = "test";
  r.quantity = quantity;
  r.integrator = integrator;
  r.time_step = h;
  r.error = error;
  return r;
}

TEST(ObservedOrder, SuccessiveOrdersPerQuantityAndIntegrator) {
  std::vector<ConvergenceRow> rows = {Row("x", "a", 0.1, 1e-2), Row("x", "b", 0.1, 1e-1), Row("x", "a", 0.05, 2.5e-3),
                                      Row("x", "b", 0.05, 5e-2), Row("y", "a", 0.05, 1.0)};
  FillSuccessiveOrders(&rows);
  EXPECT_TRUE(std::isnan(rows[0].observed_order));
  EXPECT_TRUE(std::isnan(rows[1].observed_order));
  EXPECT_NEAR(rows[2].observed_order, 2.0, 1e-12);  // against row 0, not row 1
  EXPECT_NEAR(rows[3].observed_order, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(rows[4].observed_order));  // another quantity starts afresh
}

TEST(ObservedOrder, ZeroErrorGivesNoOrder) {
  std::vector<ConvergenceRow> rows = {Row("x", "a", 0.1, 1e-2), Row("x", "a", 0.05, 0.0)};
  FillSuccessiveOrders(&rows);
  EXPECT_TRUE(std::isnan(rows[1].observed_order));
}

TEST(ObservedOrder, FitSkipsRowsAtTheFloor) {
  std::vector<ConvergenceRow> rows;
  for (double h : {0.1, 0.05, 0.025, 0.0125}) rows.push_back(Row("x", "a", h, 3.0 * h * h * h * h));
  rows.push_back(Row("x", "a", 0.00625, 1e-13));  // round-off: would pull the slope up
  const auto orders = SummariseOrders(rows, [](const ConvergenceRow&) {
    OrderSpec s;
    s.formal_order = 4;
    s.floor = 1e-12;
    return s;
  });
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_NEAR(orders[0].fitted_order, 4.0, 1e-9);
  EXPECT_EQ(orders[0].rows_fitted, 4);
  EXPECT_EQ(orders[0].formal_order, 4.0);
}

TEST(ObservedOrder, FewerThanTwoRowsAboveTheFloorGiveNaN) {
  std::vector<const ConvergenceRow*> none;
  int fitted = -1;
  EXPECT_TRUE(std::isnan(FitOrder(none, 0.0, &fitted)));
  EXPECT_EQ(fitted, 0);
}

TEST(ObservedOrder, AdaptiveRowsAreMeasuredInSteps) {
  ConvergenceRow a = Row("x", "dopri45", 1e-3, 1e-4), b = Row("x", "dopri45", 1e-3, 1e-4 / 32.0);
  a.tolerance = 1e-4, b.tolerance = 1e-6;
  a.steps = 100, b.steps = 200;
  std::vector<ConvergenceRow> rows = {a, b};
  FillSuccessiveOrders(&rows);
  EXPECT_NEAR(rows[1].observed_order, 5.0, 1e-12);
}

}  // namespace
}  // namespace sorter::engine::convergence
