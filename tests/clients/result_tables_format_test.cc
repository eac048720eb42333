#include "clients/sorterctl/result_tables_format.h"
#include "tests/clients/table_text.h"

#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace sorter::cli {
namespace {

void AddRow(v1::AdjustmentResult* r, const std::string& material, double v_belt, double v_p, double da, double db,
            double dxc, double dxn, double dt, double tau, double xa, int hits, int count) {
  v1::AdjustmentRow* row = r->add_rows();
  row->set_material(material);
  row->set_belt_velocity(v_belt);
  row->set_particle_velocity(v_p);
  row->set_delta_alpha_deg(da);
  row->set_delta_beta_deg(db);
  row->set_delta_x_c(dxc);
  row->set_delta_x_n(dxn);
  row->set_activation_duration(dt);
  row->set_activation_offset(tau);
  row->set_activation_x(xa);
  row->set_hits_timing(hits);
  row->set_hits_geometry(count);
  row->set_particle_count(count);
}

v1::Results MakeResults() {
  v1::Results results;
  results.set_job("jobs/abc123");
  results.set_result_file("abc123.h5");
  results.set_result_path("/var/lib/sorter/results/abc123.h5");
  v1::AdjustmentResult* a = results.mutable_adjustment();
  AddRow(a, "brick", 1.1, 1.0816, 5.25, -3.1, 0.0123, -0.0042, 0.0045, 0.0217, 0.0831, 47, 50);
  AddRow(a, "glass", 1.1, 1.05, 1.0, 2.0, 0.001, 0.002, 0.003, 0.004, 0.005, 12, 12);
  AddRow(a, "brick", 1.3, 1.27, -0.5, 0.25, 0.0, 0.0, 0.00012, 0.0, 0.1, 50, 50);

  v1::WorkPrecision* wp = a->mutable_work_precision();
  wp->set_material("brick");
  wp->set_belt_velocity(1.1);
  wp->set_particle_velocity(1.0816);
  v1::WorkPrecisionRow* euler = wp->add_rows();
  euler->set_integrator("forward_euler");
  euler->set_time_step(1e-4);
  euler->set_end_point_error(2.5e-5);
  euler->set_wall_time_seconds(0.000123);
  euler->set_steps(1200);
  euler->set_observed_order(std::nan(""));
  euler->set_seed_setting(true);
  v1::WorkPrecisionRow* dp = wp->add_rows();
  dp->set_integrator("dormand_prince45");
  dp->set_tolerance(1e-6);
  dp->set_end_point_error(3.25e-9);
  dp->set_wall_time_seconds(4.5e-5);
  dp->set_steps(31);
  dp->set_observed_order(4.87);
  return results;
}

TEST(ResultTables, AdjustmentRowsInMillimetresAndMilliseconds) {
  const std::string text = FormatResultsText(MakeResults());
  const auto brick = TableRows(text, "adjustment (brick)");
  ASSERT_EQ(brick.size(), 2u) << text;
  EXPECT_EQ(brick[0], (std::vector<std::string>{"1.10", "1.082", "5.25", "-3.10", "12.30", "-4.20", "4.50", "21.70",
                                                "83.10", "47/50"}))
      << text;
  EXPECT_EQ(brick[1], (std::vector<std::string>{"1.30", "1.270", "-0.50", "0.25", "0.00", "0.00", "0.12", "0.00",
                                                "100.00", "50/50"}))
      << text;
  const auto glass = TableRows(text, "adjustment (glass)");
  ASSERT_EQ(glass.size(), 1u) << text;
  EXPECT_EQ(glass[0].back(), "12/12");
  EXPECT_EQ(glass[0][4], "1.00");
}

TEST(ResultTables, HeaderNamesTheUnits) {
  const std::string text = FormatAdjustmentTables(MakeResults().adjustment());
  const std::vector<std::string> lines = Lines(text);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0], "adjustment (brick)");
  for (const char* column : {"v_belt [m/s]", "v_p [m/s]", "dalpha [deg]", "dbeta [deg]", "dx_c [mm]", "dx_n [mm]",
                             "dt [ms]", "tau [ms]", "x_A [mm]", "hits"}) {
    EXPECT_NE(lines[1].find(column), std::string::npos) << column << " missing in: " << lines[1];
  }
}

TEST(ResultTables, WorkPrecisionTableMarksTheSeedSetting) {
  const std::string text = FormatResultsText(MakeResults());
  const auto rows = TableRows(text, "work-precision (brick at 1.10 m/s)");
  ASSERT_EQ(rows.size(), 2u) << text;
  EXPECT_EQ(rows[0], (std::vector<std::string>{"*", "forward_euler", "0.0001", "-", "2.500e-05", "123.0", "1200", "-"}))
      << text;
  EXPECT_EQ(rows[1], (std::vector<std::string>{"dormand_prince45", "-", "1e-06", "3.250e-09", "45.0", "31", "4.87"}))
      << text;
  EXPECT_NE(text.find("* = the seed's setting"), std::string::npos);
}

TEST(ResultTables, EndsWithTheHdf5Path) {
  const std::vector<std::string> lines = Lines(FormatResultsText(MakeResults()));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "HDF5: /var/lib/sorter/results/abc123.h5");
}

TEST(ResultTables, NoWorkPrecisionTableWithoutRows) {
  v1::Results results = MakeResults();
  results.mutable_adjustment()->mutable_work_precision()->clear_rows();
  EXPECT_EQ(FormatResultsText(results).find("work-precision"), std::string::npos);
}

// Every AdjustmentRow field, by its proto name (not the JSON camelCase name), in order.
std::string DescriptorFieldNames() {
  const google::protobuf::Descriptor* d = v1::AdjustmentRow::descriptor();
  std::string names;
  for (int i = 0; i < d->field_count(); ++i) names += (i > 0 ? "," : "") + d->field(i)->name();
  return names;
}

TEST(ResultCsv, HeaderIsTheProtoFieldNames) {
  // The fields of results.proto at the time of writing; later fields may follow them.
  const std::string known =
      "material,belt_velocity,particle_velocity,delta_alpha_deg,delta_beta_deg,delta_x_c,delta_x_n,alpha_deg,"
      "beta_deg,x_c,x_n,activation_duration,activation_offset,edge_x,activation_x,accept_x,objective_geometry,"
      "objective_timing,term_distance,term_crossing,term_angle,particle_count,hits_geometry,hits_timing,"
      "generations_geometry,generations_timing,evaluations";
  const std::string header = AdjustmentCsvHeader();
  EXPECT_EQ(header.substr(0, known.size()), known);
  EXPECT_TRUE(header.size() == known.size() || header[known.size()] == ',') << header;
  EXPECT_EQ(header, DescriptorFieldNames());
  const std::vector<std::string> lines = Lines(FormatAdjustmentCsv(MakeResults().adjustment()));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], header);
}

TEST(ResultCsv, RowsKeepSiUnitsAndFullPrecision) {
  const std::vector<std::string> lines = Lines(FormatAdjustmentCsv(MakeResults().adjustment()));
  ASSERT_EQ(lines.size(), 4u);
  const std::string known =
      "brick,1.1,1.0816,5.25,-3.1,0.0123,-0.0042,0,0,0,0,0.0045,0.0217,0,0.0831,0,0,0,0,0,0,50,50,47,0,0,0";
  EXPECT_EQ(lines[1].substr(0, known.size()), known) << lines[1];
  EXPECT_EQ(std::count(lines[1].begin(), lines[1].end(), ','), v1::AdjustmentRow::descriptor()->field_count() - 1);
}

TEST(ResultCsv, QuotesTextWithCommas) {
  v1::AdjustmentResult r;
  r.add_rows()->set_material("brick, red \"fine\"");
  const std::vector<std::string> lines = Lines(FormatAdjustmentCsv(r));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].rfind("\"brick, red \"\"fine\"\"\",0,", 0), 0u) << lines[1];
}

}  // namespace
}  // namespace sorter::cli
