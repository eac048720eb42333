// sorterctl's sweep table and CSV (clients/sorterctl/sweep_format.h).
#include "clients/sorterctl/sweep_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "clients/sorterctl/result_tables_format.h"

namespace sorter::cli {
namespace {

v1::SweepResult TwoPoints() {
  v1::SweepResult r;
  v1::SweepRow* ok = r.add_rows();
  ok->set_child_job("jobs/j0000000000000001");
  ok->set_belt_velocity(1.1);
  ok->set_mass_flow(0.1);
  ok->set_mixture("20:80");
  ok->set_model("tracking");
  ok->set_valve_mode("lagged");
  ok->set_state("SUCCEEDED");
  ok->set_tnr(0.931);
  ok->set_tnr_lo(0.902);
  ok->set_tnr_hi(0.953);
  ok->set_tpr(0.88);
  ok->set_tpr_lo(0.85);
  ok->set_tpr_hi(0.905);
  ok->set_reject_lost_share(0.01);
  ok->set_accept_lost_share(0.025);
  ok->set_activations(412);
  ok->set_narrowed_share(0.04);
  ok->set_measured_particle_velocity(1.052);
  ok->set_wall_time_seconds(63.25);
  v1::SweepRow* bad = r.add_rows();
  const double nan = std::nan("");
  bad->set_child_job("jobs/j0000000000000002");
  bad->set_belt_velocity(1.3);
  bad->set_mass_flow(0.5);
  bad->set_model("line_scan");
  bad->set_valve_mode("instantaneous");
  bad->set_state("FAILED");
  for (auto set : {&v1::SweepRow::set_tnr, &v1::SweepRow::set_tnr_lo, &v1::SweepRow::set_tnr_hi,
                   &v1::SweepRow::set_tpr, &v1::SweepRow::set_tpr_lo, &v1::SweepRow::set_tpr_hi,
                   &v1::SweepRow::set_reject_lost_share, &v1::SweepRow::set_accept_lost_share,
                   &v1::SweepRow::set_narrowed_share, &v1::SweepRow::set_measured_particle_velocity,
                   &v1::SweepRow::set_wall_time_seconds}) {
    (bad->*set)(nan);
  }
  bad->set_activations(-1);
  return r;
}

TEST(SweepFormat, TableHasOneRowPerPointAndDashesForMissingNumbers) {
  const std::string text = FormatSweepTable(TwoPoints());
  EXPECT_EQ(text,
            "sweep (2 points, 1 succeeded)\n"
            "#  v_belt [m/s]  m_dot [g/s]  mixture  model      valves         state                TNR [%]  "
            "          TPR [%]  lost rej/acc [%]  activations  narrowed [%]  v_p [m/s]  wall [s]  job\n"
            "-  ------------  -----------  -------  ---------  -------------  ---------  -----------------  "
            "-----------------  ----------------  -----------  ------------  ---------  --------  -----------------\n"
            "0          1.10          100  20:80    tracking   lagged         SUCCEEDED  93.1 [90.2, 95.3]  "
            "88.0 [85.0, 90.5]           1.0/2.5          412           4.0      1.052      63.2  j0000000000000001\n"
            "1          1.30          500  -        line_scan  instantaneous  FAILED                     -  "
            "                -                 -            -             -          -         -  j0000000000000002\n");
}

TEST(SweepFormat, CsvHasTheFieldNamesAndShortestNumbers) {
  EXPECT_EQ(FormatSweepCsv(TwoPoints()),
            "child_job,belt_velocity,mass_flow,mixture,model,valve_mode,state,tnr,tnr_lo,tnr_hi,tpr,tpr_lo,tpr_hi,"
            "reject_lost_share,accept_lost_share,activations,narrowed_share,measured_particle_velocity,"
            "wall_time_seconds\n"
            "jobs/j0000000000000001,1.1,0.1,20:80,tracking,lagged,SUCCEEDED,0.931,0.902,0.953,0.88,0.85,0.905,0.01,"
            "0.025,412,0.04,1.052,63.25\n"
            "jobs/j0000000000000002,1.3,0.5,,line_scan,instantaneous,FAILED,nan,nan,nan,nan,nan,nan,nan,nan,-1,nan,"
            "nan,nan\n");
}

TEST(SweepFormat, ResultsCommandsPrintTheSweep) {
  v1::Results results;
  results.set_job("jobs/jparent");
  *results.mutable_sweep() = TwoPoints();
  EXPECT_NE(FormatResultsText(results).find("sweep (2 points, 1 succeeded)"), std::string::npos);
  EXPECT_EQ(FormatResultsCsv(results), FormatSweepCsv(results.sweep()));
}

}  // namespace
}  // namespace sorter::cli
