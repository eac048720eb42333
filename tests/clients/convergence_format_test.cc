// sorterctl's convergence tables and CSV (clients/sorterctl/convergence_format.h,
// result_tables_format.h): every row with its order, NaN as "-", the Wilson interval of a
// rate, the orders table, and the CSV with the proto's field names.
#include "clients/sorterctl/convergence_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "clients/sorterctl/result_tables_format.h"

namespace sorter::cli {
namespace {

v1::ConvergenceResult Table() {
  v1::ConvergenceResult r;
  r.set_subject("sorting");
  r.set_reference("the run at the finest step, 6.25e-06 s");
  for (int i = 0; i < 2; ++i) {
    v1::ConvergenceRow* row = r.add_rows();
    row->set_subject("sorting");
    row->set_quantity("tnr");
    row->set_unit("1");
    row->set_integrator("velocity_verlet_drag_relaxation");
    row->set_time_step(i == 0 ? 2.5e-5 : 1.25e-5);
    row->set_value(i == 0 ? 0.8 : 0.7);
    row->set_reference(0.7);
    row->set_error(i == 0 ? 0.1 : 0.0);
    row->set_wall_time_seconds(4.1);
    row->set_steps(i == 0 ? 32000 : 64000);
    row->set_observed_order(NAN);
    row->set_interval_lo(0.592);
    row->set_interval_hi(0.894);
  }
  v1::ConvergenceOrderRow* o = r.add_orders();
  o->set_quantity("tnr");
  o->set_integrator("velocity_verlet_drag_relaxation");
  o->set_fitted_order(NAN);
  o->set_formal_order(NAN);
  o->set_rows_fitted(1);
  o->set_smooth(false);
  o->set_note("counts of particles");
  return r;
}

TEST(ConvergenceFormatTest, TableHasEveryRowAndTheOrders) {
  const std::string text = FormatConvergenceTables(Table());
  EXPECT_NE(text.find("convergence sorting (reference: the run at the finest step"), std::string::npos) << text;
  EXPECT_NE(text.find("2.5e-05"), std::string::npos) << text;
  EXPECT_NE(text.find("1.25e-05"), std::string::npos) << text;
  EXPECT_NE(text.find("[59.2, 89.4]"), std::string::npos) << text;
  EXPECT_NE(text.find("32000"), std::string::npos) << text;
  EXPECT_NE(text.find("observed orders"), std::string::npos) << text;
  EXPECT_NE(text.find("counts of particles"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;  // NaN prints as "-"
}

TEST(ConvergenceFormatTest, ResultsTextAndCsvDispatchOnTheKind) {
  v1::Results results;
  *results.mutable_convergence() = Table();
  EXPECT_NE(FormatResultsText(results).find("observed orders"), std::string::npos);
  const std::string csv = FormatResultsCsv(results);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "subject,quantity,unit,integrator,time_step,tolerance,value,reference,error,wall_time_seconds,steps,"
            "observed_order,interval_lo,interval_hi");
  EXPECT_NE(csv.find("sorting,tnr,1,velocity_verlet_drag_relaxation,2.5e-05"), std::string::npos) << csv;
}

}  // namespace
}  // namespace sorter::cli
