// `sorterctl results` for a transport job: readable text tables, the rows in --format json
// and the edge table as CSV.
#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "clients/sorterctl/proto_json.h"
#include "clients/sorterctl/result_tables_format.h"
#include "tests/clients/table_text.h"

namespace sorter::cli {
namespace {

v1::Results Sample() {
  v1::Results r;
  r.set_job("jobs/j0123456789abcdef");
  r.set_result_path("/data/results/j0123456789abcdef-1.h5");
  v1::TransportResult* t = r.mutable_transport();
  for (double flow : {0.1, 0.5}) {
    for (double v : {0.9, 1.1}) {
      for (const char* material : {"brick", "sand_lime_brick"}) {
        v1::TransportEdgeRow* e = t->add_edge();
        e->set_belt_velocity(v);
        e->set_mass_flow(flow);
        e->set_material(material);
        e->set_count(100);
        e->set_mean_velocity(0.9 * v);
        e->set_velocity_std(0.05);
        e->set_velocity_p05(v - 0.18);
        e->set_velocity_p95(v);
        e->set_mean_lateral_velocity(0.01);
        e->set_occupancy(0.0123);
        e->set_slip(0.1);
      }
      v1::TransportPointRow* p = t->add_points();
      p->set_belt_velocity(v);
      p->set_mass_flow(flow);
      p->set_occupancy(0.05);
      p->set_occupancy_std(0.004);
      p->set_inserted(500);
      p->set_crossed(400);
      p->set_lost(1);
      p->set_inlet_deferred(0);
      p->set_peak_clumps(120);
      p->set_steps(500000);
      p->set_sphere_steps(600000000);
      p->set_wall_time_seconds(80.25);
      p->set_sphere_steps_per_second(7.5e6);
    }
  }
  v1::TransportTimeRow* s = t->add_time_series();
  s->set_mean_velocity(std::numeric_limits<double>::quiet_NaN());
  return r;
}

TEST(TransportFormat, EdgeTablesPerMassFlowAndPointSummary) {
  const std::string text = FormatResultsText(Sample());
  const auto slow = TableRows(text, "transport edge (100 g/s)");
  ASSERT_EQ(slow.size(), 4u) << text;
  EXPECT_EQ(slow[0], (std::vector<std::string>{"0.90", "brick", "100", "0.810", "0.050", "0.720", "0.900", "0.010",
                                               "1.23", "10.00"}));
  EXPECT_EQ(slow[1][1], "sand_lime_brick");
  EXPECT_EQ(TableRows(text, "transport edge (500 g/s)").size(), 4u);
  const auto points = TableRows(text, "transport points");
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[3], (std::vector<std::string>{"1.10", "500", "5.00", "0.40", "500", "400", "1", "0", "120",
                                                 "500000", "80.2", "7.50"}));
  EXPECT_NE(text.find("HDF5: /data/results/j0123456789abcdef-1.h5"), std::string::npos);
  EXPECT_NE(text.find("v_mean [m/s]"), std::string::npos);
}

TEST(TransportFormat, JsonCarriesTheRows) {
  const std::string json = ToJson(Sample());
  // lowerCamelCase, as the HTTP API and sorter-sim print.
  for (const char* part : {"\"transport\"", "\"edge\"", "\"meanVelocity\"", "\"points\"", "\"sphereStepsPerSecond\"",
                           "\"timeSeries\"", "\"NaN\""}) {
    EXPECT_NE(json.find(part), std::string::npos) << part << " in " << json;
  }
  EXPECT_EQ(json.find("\"mean_velocity\""), std::string::npos) << json;
}

TEST(TransportFormat, CsvIsTheEdgeTable) {
  const std::vector<std::string> lines = Lines(FormatResultsCsv(Sample()));
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_EQ(lines[0],
            "belt_velocity,mass_flow,material,count,mass_flow_at_edge,mean_velocity,velocity_std,velocity_p05,"
            "velocity_p95,mean_lateral_velocity,occupancy,slip");
  EXPECT_EQ(lines[1], "0.9,0.1,brick,100,0,0.81,0.05,0.72,0.9,0.01,0.0123,0.1");
}

TEST(TransportFormat, EmptyResult) {
  EXPECT_EQ(FormatTransportTables(v1::TransportResult()), "(no transport rows)\n");
}

}  // namespace
}  // namespace sorter::cli
