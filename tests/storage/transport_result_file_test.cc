// A TransportResult written to an HDF5 result file reads back field for field, with the
// documented units on the columns (storage/FORMAT.md "Transport results").
#include <google/protobuf/util/field_comparator.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "storage/result_file.h"
#include "storage/result_tables.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

v1::Results SampleTransportResults() {
  v1::Results r;
  v1::Provenance* p = r.mutable_provenance();
  p->set_engine_version("test");
  p->set_git_commit("abc");
  p->set_seed(7);
  p->set_threads(2);
  p->set_wall_time_seconds(1.5);
  p->set_created_utc("2024-05-01T12:34:56Z");
  p->set_host("h");
  v1::TransportResult* t = r.mutable_transport();
  for (const char* material : {"brick", "sand_lime_brick"}) {
    v1::TransportEdgeRow* e = t->add_edge();
    e->set_belt_velocity(1.5);
    e->set_mass_flow(0.05);
    e->set_material(material);
    e->set_count(123);
    e->set_mass_flow_at_edge(0.024);
    e->set_mean_velocity(1.31);
    e->set_velocity_std(0.07);
    e->set_velocity_p05(1.2);
    e->set_velocity_p95(1.42);
    e->set_mean_lateral_velocity(0.02);
    e->set_occupancy(0.031);
    e->set_slip(1 - 1.31 / 1.5);
  }
  v1::TransportPointRow* pt = t->add_points();
  pt->set_belt_velocity(1.5);
  pt->set_mass_flow(0.05);
  pt->set_occupancy(0.06);
  pt->set_occupancy_std(0.01);
  pt->set_inserted(400);
  pt->set_crossed(300);
  pt->set_lost(2);
  pt->set_inlet_deferred(5);
  pt->set_peak_clumps(150);
  pt->set_steps(24000);
  pt->set_sphere_steps(int64_t{1} << 40);  // beyond int32, exact in float64
  pt->set_wall_time_seconds(12.5);
  pt->set_sphere_steps_per_second(2.5e6);
  for (int i = 0; i < 3; ++i) {
    v1::TransportHistogramRow* h = t->add_histogram();
    h->set_belt_velocity(1.5);
    h->set_mass_flow(0.05);
    h->set_material("brick");
    h->set_velocity_lo(0.3 * i);
    h->set_velocity_hi(0.3 * (i + 1));
    h->set_count(i);
    h->set_fraction(i / 3.0);
  }
  for (const char* material : {"", "brick"}) {
    v1::TransportTimeRow* s = t->add_time_series();
    s->set_belt_velocity(1.5);
    s->set_mass_flow(0.05);
    s->set_time(0.01);
    s->set_material(material);
    s->set_crossings(0);
    s->set_mean_velocity(std::numeric_limits<double>::quiet_NaN());  // none crossed
    s->set_occupancy(0.0);
    s->set_clumps_in_scene(17);
  }
  return r;
}

TEST(TransportResultFile, RoundTripWithUnits) {
  test_util::TempDir dir;
  const std::string path = dir.File("j0123456789abcdef-1.h5");
  const v1::Results written = SampleTransportResults();
  ASSERT_TRUE(WriteResultFile(path, "j0123456789abcdef", "transport", "{}", written).ok());

  v1::Results read;
  const Status s = ReadResultFile(path, &read);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_TRUE(read.has_transport());
  google::protobuf::util::DefaultFieldComparator nan_equal;
  nan_equal.set_treat_nan_as_equal(true);
  google::protobuf::util::MessageDifferencer diff;
  diff.set_field_comparator(&nan_equal);
  std::string report;
  diff.ReportDifferencesToString(&report);
  EXPECT_TRUE(diff.Compare(written.transport(), read.transport())) << report;
  EXPECT_TRUE(std::isnan(read.transport().time_series(0).mean_velocity()));

  ResultFileReader r;
  ASSERT_TRUE(r.Open(path).ok());
  std::string kind;
  ASSERT_TRUE(r.ReadStringAttribute("/", "run_kind", &kind).ok());
  EXPECT_EQ(kind, "transport");
  const struct {
    const char* table;
    const char* column;
    const char* units;
  } expected[] = {
      {"/transport/edge", "mean_velocity", "m/s"},     {"/transport/edge", "mass_flow", "kg/s"},
      {"/transport/edge", "mass_flow_at_edge", "kg/s"}, {"/transport/edge", "velocity_p95", "m/s"},
      {"/transport/edge", "occupancy", "1"},           {"/transport/edge", "count", "1"},
      {"/transport/points", "wall_time_seconds", "s"}, {"/transport/points", "sphere_steps_per_second", "1/s"},
      {"/transport/histogram", "velocity_lo", "m/s"},  {"/transport/time_series", "time", "s"},
  };
  for (const auto& e : expected) {
    Table table;
    ASSERT_TRUE(r.ReadTable(e.table, &table).ok()) << e.table;
    const NumericColumn* col = table.FindNumeric(e.column);
    ASSERT_NE(col, nullptr) << e.table << "/" << e.column;
    EXPECT_EQ(col->units, e.units) << e.table << "/" << e.column;
  }
  Table edge;
  ASSERT_TRUE(r.ReadTable("/transport/edge", &edge).ok());
  ASSERT_NE(edge.FindText("material"), nullptr);
  EXPECT_EQ(edge.rows(), 2u);
}

TEST(TransportResultFile, EmptyTablesRoundTrip) {
  test_util::TempDir dir;
  const std::string path = dir.File("j0123456789abcdef-2.h5");
  v1::Results written;
  written.mutable_transport();
  ASSERT_TRUE(WriteResultFile(path, "j0123456789abcdef", "transport", "{}", written).ok());
  v1::Results read;
  ASSERT_TRUE(ReadResultFile(path, &read).ok());
  EXPECT_TRUE(read.has_transport());
  EXPECT_EQ(read.transport().edge_size(), 0);
}

}  // namespace
}  // namespace sorter::storage
