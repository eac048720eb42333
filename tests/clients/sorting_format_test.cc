// `sorterctl results` and `sorterctl activations` for a sorting job: the summary and rate
// tables (rates with their Wilson intervals), the rates as CSV, and the nozzle log as a
// fixed-width table and as CSV.
#include "clients/sorterctl/sorting_format.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "clients/sorterctl/result_tables_format.h"
#include "tests/clients/table_text.h"

namespace sorter::cli {
namespace {

v1::Results Sample() {
  v1::Results r;
  r.set_job("jobs/j0123456789abcdef");
  r.set_result_path("/data/results/j0123456789abcdef-1.h5");
  v1::SortingResult* so = r.mutable_sorting();
  v1::SortingSummaryRow* s = so->add_summary();
  s->set_belt_velocity(1.1);
  s->set_mass_flow(0.1);
  s->set_model("tracking");
  s->set_valve_mode("lagged");
  s->set_measured_particle_velocity(1.0432);
  s->set_line_scan_velocity(std::numeric_limits<double>::quiet_NaN());
  s->set_arrangement_optimised(true);
  s->set_nozzle_x(0.0061);
  s->set_jet_angle_deg(31.25);
  s->set_reject_x(0.1402);
  s->set_opening_angle_deg(58.5);
  s->set_accept_x(0.2105);
  s->set_activation_x(0.0305);
  s->set_activation_duration(4.4e-3);
  s->set_inserted(2500);
  s->set_activations(1800);
  s->set_narrowed(72);
  s->set_narrowed_share(0.04);
  s->set_blocked(5);
  s->set_merged(30);
  s->set_tracks_started(2510);
  s->set_tracks_dropped(4);
  s->set_simulated_time(5);
  s->set_steps(500000);
  s->set_wall_time_seconds(3456.7);
  s->set_sphere_steps_per_second(2.5e6);
  v1::SortingRateRow* reject = so->add_rates();
  reject->set_particle_class("reject");
  reject->set_with_fate(400);
  reject->set_correct(372);
  reject->set_wrong(20);
  reject->set_lost(8);
  reject->set_in_flight(3);
  reject->set_rate(0.93);
  reject->set_rate_lo(0.9018);
  reject->set_rate_hi(0.9510);
  reject->set_wrong_share(0.05);
  reject->set_lost_share(0.02);
  reject->set_mass_recovery(0.941);
  reject->set_purity(0.8);
  v1::SortingRateRow* accept = so->add_rates();
  accept->set_particle_class("accept");
  accept->set_rate(std::numeric_limits<double>::quiet_NaN());  // no accept particle with a fate
  accept->set_purity(std::numeric_limits<double>::quiet_NaN());
  so->set_nozzle_log_rows(1800);
  return r;
}

TEST(SortingFormat, ResultsTextHasTheSummaryAndRatesWithIntervals) {
  const std::string text = FormatResultsText(Sample());
  EXPECT_NE(text.find("sorting summary\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  model         tracking, lagged valves\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  measured v_p  1.043 m/s"), std::string::npos) << text;
  EXPECT_EQ(text.find("line-scan v"), std::string::npos) << "NaN: not a line-scan run";
  EXPECT_NE(text.find("optimised: nozzle x 6.100 mm, beta 31.25 deg; reject x 140.200 mm, alpha 58.50 deg; accept x "
                      "210.500 mm"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("x_A 30.500 mm, dt 4.400 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("1800 (narrowed 72 = 4.0 %, blocked 5, merged 30)"), std::string::npos) << text;
  EXPECT_NE(text.find("  nozzle log    1800 rows"), std::string::npos) << text;
  const std::vector<std::vector<std::string>> rows = TableRows(text, "sorting rates");
  ASSERT_EQ(rows.size(), 2u);
  // class rate n correct wrong lost in-flight rate [lo, hi] wrong lost recovery purity
  EXPECT_EQ(rows[0], (std::vector<std::string>{"reject", "TNR", "400", "372", "20", "8", "3", "93.0", "[90.2,", "95.1]",
                                               "5.0", "2.0", "94.1", "80.0"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"accept", "TPR", "0", "0", "0", "0", "0", "-", "-", "-", "-", "-"}));
  EXPECT_NE(text.find("HDF5: /data/results/j0123456789abcdef-1.h5"), std::string::npos);
}

TEST(SortingFormat, ResultsCsvIsTheRatesTable) {
  const std::vector<std::string> lines = Lines(FormatResultsCsv(Sample()));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "particle_class,with_fate,correct,wrong,lost,in_flight,rate,rate_lo,rate_hi,wrong_share,lost_share,"
            "mass_recovery,purity");
  EXPECT_EQ(lines[1], "reject,400,372,20,8,3,0.93,0.9018,0.951,0.05,0.02,0.941,0.8");
  EXPECT_EQ(lines[2], "accept,0,0,0,0,0,nan,0,0,0,0,0,nan");
}

google::protobuf::RepeatedPtrField<v1::NozzleLogRow> Log() {
  google::protobuf::RepeatedPtrField<v1::NozzleLogRow> rows;
  v1::NozzleLogRow* a = rows.Add();
  a->set_nozzle(16);
  a->set_particle(42);
  a->set_issued_at(1.2345);
  a->set_requested_start(1.25);
  a->set_requested_end(1.2544);
  a->set_effective_start(1.25);
  a->set_effective_end(1.2544);
  v1::NozzleLogRow* b = rows.Add();
  b->set_nozzle(17);
  b->set_particle(43);
  b->set_issued_at(1.2346);
  b->set_requested_start(1.2551);
  b->set_requested_end(1.2595);
  b->set_effective_start(1.2564);
  b->set_effective_end(1.2595);
  b->set_narrowed(true);
  b->set_merged(true);
  v1::NozzleLogRow* c = rows.Add();
  c->set_nozzle(3);
  c->set_particle(44);
  c->set_blocked(true);
  return rows;
}

TEST(SortingFormat, ActivationsTableIsFixedWidth) {
  const std::string header = ActivationsTableHeader();
  const std::string body = FormatActivationsTableRows(Log());
  const std::vector<std::string> lines = Lines(header + body);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(Words(lines[1]), (std::vector<std::string>{"16", "42", "1234.500", "1250.000", "..", "1254.400", "1250.000",
                                                        "..", "1254.400", "4.400"}));
  EXPECT_EQ(Words(lines[2]), (std::vector<std::string>{"17", "43", "1234.600", "1255.100", "..", "1259.500", "1256.400",
                                                        "..", "1259.500", "3.100", "NM"}));
  EXPECT_EQ(Words(lines[3]).back(), "B");
  EXPECT_EQ(Words(lines[3])[6], "-") << "a blocked window has no effective part";
  // Pages printed one after another line up: every row as wide as the header up to flags.
  EXPECT_EQ(lines[0].find("flags"), lines[2].find("NM"));
  for (const std::string& line : lines) EXPECT_NE(line.back(), ' ') << "no trailing spaces";
}

TEST(SortingFormat, ActivationsCsv) {
  EXPECT_EQ(ActivationsCsvHeader(),
            "nozzle,particle,issued_at,requested_start,requested_end,effective_start,effective_end,narrowed,blocked,"
            "merged\n");
  const std::vector<std::string> lines = Lines(FormatActivationsCsvRows(Log()));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "17,43,1.2346,1.2551,1.2595,1.2564,1.2595,true,false,true");
  EXPECT_EQ(lines[2], "3,44,0,0,0,0,0,false,true,false");
}

}  // namespace
}  // namespace sorter::cli
