// Sorting results in HDF5 (storage/FORMAT.md "Sorting results"): the four tables read back
// field for field with their units, and the nozzle log, appended in blocks into the staged
// file, reads back row for row in pages, with and without a nozzle filter. The file's
// layout (chunked, extendible columns) is checked with HDF5 directly.
#include <google/protobuf/util/field_comparator.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "storage/nozzle_log_file.h"
#include "storage/result_file.h"
#include "storage/result_tables.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using google::protobuf::util::MessageDifferencer;

constexpr int kNozzles = 32;

v1::Results SampleSortingResults(int64_t nozzle_log_rows) {
  v1::Results r;
  v1::Provenance* p = r.mutable_provenance();
  p->set_engine_version("test");
  p->set_git_commit("abc");
  p->set_seed(3);
  p->set_threads(2);
  p->set_wall_time_seconds(4.5);
  p->set_created_utc("2024-05-01T12:34:56Z");
  p->set_host("h");
  v1::SortingResult* so = r.mutable_sorting();
  so->add_warnings("expected belt coverage 62 % is above optical sorting's limit of 50 %");
  so->add_warnings("second warning");
  v1::SortingErrorBudget* b = so->mutable_error_budget();
  b->set_sampled(32);
  b->set_fate_changes(1);
  b->set_fate_change_share(1.0 / 32);
  b->set_fate_change_lo(0.0055);
  b->set_fate_change_hi(0.157);
  b->set_mean_crossing_shift(4.1e-5);
  b->set_max_crossing_shift(std::numeric_limits<double>::quiet_NaN());
  b->set_interaction_changes(3);
  b->set_wall_time_seconds(1.45);
  v1::SortingSummaryRow* s = so->add_summary();
  s->set_belt_velocity(1.1);
  s->set_mass_flow(0.1);
  s->set_model("tracking");
  s->set_valve_mode("lagged");
  s->set_measured_particle_velocity(1.04);
  s->set_line_scan_velocity(1.04);
  s->set_arrangement_optimised(true);
  s->set_nozzle_x(0.006);
  s->set_nozzle_z(-0.0185);
  s->set_jet_angle_deg(31.5);
  s->set_reject_x(0.14);
  s->set_reject_z(-0.02);
  s->set_opening_angle_deg(58.2);
  s->set_accept_x(0.21);
  s->set_activation_x(0.03);
  s->set_activation_duration(4.4e-3);
  s->set_inserted(2500);
  s->set_activations(1800);
  s->set_narrowed(90);
  s->set_blocked(12);
  s->set_merged(40);
  s->set_narrowed_share(0.05);
  s->set_tracks_started(2600);
  s->set_tracks_dropped(3);
  s->set_simulated_time(5.0);
  s->set_stopped_at_target(false);
  s->set_steps(500000);
  s->set_sphere_steps(int64_t{1} << 40);  // beyond int32, exact in float64
  s->set_wall_time_seconds(3600.5);
  s->set_sphere_steps_per_second(2.5e6);
  s->set_peak_clumps(1194);
  s->set_peak_spheres(10052);
  s->set_neighbour_rebuilds(25134);
  for (const char* stage : {"contacts", "control.fates", "optimise"}) {
    v1::SortingStageRow* st = so->add_step_profile();
    st->set_stage(stage);
    st->set_seconds(12.5);
    st->set_share(0.25);
    st->set_per_step_us(std::string(stage) == "optimise" ? std::numeric_limits<double>::quiet_NaN() : 25.0);
  }
  for (const char* cls : {"reject", "accept"}) {
    v1::SortingRateRow* rate = so->add_rates();
    rate->set_particle_class(cls);
    rate->set_with_fate(500);
    rate->set_correct(470);
    rate->set_wrong(20);
    rate->set_lost(10);
    rate->set_in_flight(4);
    rate->set_rate(0.94);
    rate->set_rate_lo(0.917);
    rate->set_rate_hi(0.957);
    rate->set_wrong_share(0.04);
    rate->set_lost_share(0.02);
    rate->set_mass_recovery(0.95);
    rate->set_purity(0.9);
  }
  so->mutable_rates(1)->set_rate(std::numeric_limits<double>::quiet_NaN());  // a class without fates
  for (int i = 0; i < 3; ++i) {
    v1::SortingRateSampleRow* t = so->add_rate_series();
    t->set_time(1.05 + 0.05 * i);
    t->set_reject_with_fate(10 * i);
    t->set_accept_with_fate(40 * i);
    t->set_tnr(0.9);
    t->set_tnr_lo(0.8);
    t->set_tnr_hi(0.95);
    t->set_tpr(0.97);
    t->set_tpr_lo(0.9);
    t->set_tpr_hi(0.99);
    t->set_activations(30 * i);
  }
  for (int i = 0; i < 2; ++i) {
    v1::ParticleFateRow* f = so->add_fates();
    f->set_particle(static_cast<uint32_t>(4000000000u + i));  // beyond int32
    f->set_material(i == 0 ? "sand_lime_brick" : "brick");
    f->set_reject(i == 0);
    f->set_detected(true);
    f->set_classified_reject(i == 0);
    f->set_commands(i == 0 ? 2 : 0);
    f->set_fate(i == 0 ? "reject_container" : "accept_container");
    f->set_time(1.234 + i);
    f->set_mass(2.1e-4);
    f->set_edge_velocity(i == 0 ? 1.05 : std::numeric_limits<double>::quiet_NaN());
  }
  so->set_nozzle_log_rows(nozzle_log_rows);
  return r;
}

// Row i of a synthetic log: every field a function of i, so a misplaced row shows.
v1::NozzleLogRow LogRow(int64_t i) {
  v1::NozzleLogRow row;
  row.set_nozzle(static_cast<int32_t>((i * 7) % kNozzles));
  row.set_particle(static_cast<uint32_t>(i / 2));
  row.set_issued_at(1e-4 * static_cast<double>(i));
  row.set_requested_start(1e-4 * static_cast<double>(i) + 0.01);
  row.set_requested_end(1e-4 * static_cast<double>(i) + 0.0144);
  row.set_effective_start(1e-4 * static_cast<double>(i) + 0.011);
  row.set_effective_end(1e-4 * static_cast<double>(i) + 0.0144);
  row.set_narrowed(i % 3 == 0);
  row.set_blocked(i % 5 == 0);
  row.set_merged(i % 11 == 0);
  return row;
}

// The staged result, then the log appended in blocks of `block` rows, published to `final`.
void WriteWithLog(const std::string& final_path, int64_t rows, int block) {
  const std::string staged = final_path + ".staged";
  ASSERT_TRUE(WriteResultFile(staged, "j1", "sorting", "{}", SampleSortingResults(rows)).ok());
  NozzleLogWriter w;
  ASSERT_TRUE(w.Open(staged, kNozzles).ok());
  NozzleLogRows buffer;
  for (int64_t i = 0; i < rows; ++i) {
    *buffer.Add() = LogRow(i);
    if (buffer.size() == block || i + 1 == rows) {
      const Status s = w.Append(buffer);
      ASSERT_TRUE(s.ok()) << s.ToString();
      buffer.Clear();
    }
  }
  EXPECT_EQ(w.rows(), rows);
  const Status s = w.Publish(final_path);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_FALSE(std::filesystem::exists(staged));
}

TEST(SortingTables, RoundTripFieldForFieldWithUnits) {
  test_util::TempDir dir;
  const std::string path = dir.File("s.h5");
  const v1::Results written = SampleSortingResults(0);
  ASSERT_TRUE(WriteResultFile(path, "j1", "sorting", "{}", written).ok());
  v1::Results read;
  const Status s = ReadResultFile(path, &read);
  ASSERT_TRUE(s.ok()) << s.ToString();
  MessageDifferencer diff;
  // Exact, and NaN ("no fates", "did not leave the belt") must survive as NaN.
  google::protobuf::util::DefaultFieldComparator comparator;
  comparator.set_float_comparison(google::protobuf::util::DefaultFieldComparator::EXACT);
  comparator.set_treat_nan_as_equal(true);
  diff.set_field_comparator(&comparator);
  std::string report;
  diff.ReportDifferencesToString(&report);
  EXPECT_TRUE(diff.Compare(written.sorting(), read.sorting())) << report;

  ResultFileReader r;
  ASSERT_TRUE(r.Open(path).ok());
  Table summary, rates, fates;
  ASSERT_TRUE(r.ReadTable("/sorting/summary", &summary).ok());
  ASSERT_TRUE(r.ReadTable("/sorting/rates", &rates).ok());
  ASSERT_TRUE(r.ReadTable("/sorting/fates", &fates).ok());
  EXPECT_EQ(summary.FindNumeric("measured_particle_velocity")->units, "m/s");
  EXPECT_EQ(summary.FindNumeric("jet_angle_deg")->units, "deg");
  EXPECT_EQ(summary.FindNumeric("reject_z")->units, "m");
  EXPECT_EQ(summary.FindNumeric("activation_duration")->units, "s");
  EXPECT_EQ(rates.FindNumeric("rate_lo")->units, "1");
  EXPECT_EQ(fates.FindNumeric("edge_velocity")->units, "m/s");
  EXPECT_EQ(fates.FindNumeric("mass")->units, "kg");
  EXPECT_NE(fates.FindText("fate"), nullptr);
  Table profile;
  ASSERT_TRUE(r.ReadTable("/sorting/step_profile", &profile).ok());
  EXPECT_EQ(profile.FindNumeric("seconds")->units, "s");
  EXPECT_EQ(profile.FindNumeric("per_step_us")->units, "us");
  EXPECT_EQ(profile.FindNumeric("share")->units, "1");
  Table budget;
  ASSERT_TRUE(r.ReadTable("/sorting/error_budget", &budget).ok());
  EXPECT_EQ(budget.FindNumeric("mean_crossing_shift")->units, "m");
  EXPECT_EQ(budget.FindNumeric("wall_time_seconds")->units, "s");
}

TEST(SortingTables, NozzleLogOfAQuarterMillionRowsReadsBackInPages) {
  test_util::TempDir dir;
  const std::string path = dir.File("log.h5");
  constexpr int64_t kRows = 250000;
  // A block size that is not a multiple of the chunk, so appends straddle chunks.
  WriteWithLog(path, kRows, 50000 - 3);

  v1::Results results;
  ASSERT_TRUE(ReadResultFile(path, &results).ok());
  EXPECT_EQ(results.sorting().nozzle_log_rows(), kRows);
  EXPECT_EQ(results.sorting().summary(0).activations(), 1800);  // the tables are untouched

  NozzleLogReader reader;
  ASSERT_TRUE(reader.Open(path).ok());
  ASSERT_EQ(reader.rows(), kRows);
  int64_t per_nozzle_sum = 0;
  for (int n = 0; n < kNozzles; ++n) per_nozzle_sum += reader.RowsOfNozzle(n);
  EXPECT_EQ(per_nozzle_sum, kRows);
  EXPECT_EQ(reader.RowsOfNozzle(kNozzles), 0);

  // Every row, in pages of the server's largest size.
  int64_t start = 0, seen = 0;
  while (start < reader.rows()) {
    NozzleLogRows page;
    int64_t next = 0;
    ASSERT_TRUE(reader.Read(start, 10000, -1, &page, &next).ok());
    ASSERT_EQ(next, start + page.size());
    for (const v1::NozzleLogRow& row : page) {
      ASSERT_TRUE(MessageDifferencer::Equals(row, LogRow(seen))) << "row " << seen << ": " << row.ShortDebugString();
      ++seen;
    }
    start = next;
  }
  EXPECT_EQ(seen, kRows);

  // One nozzle, against a direct filter of the rows written.
  const int nozzle = 5;
  int64_t expected = 0;
  for (int64_t i = 0; i < kRows; ++i) expected += LogRow(i).nozzle() == nozzle;
  EXPECT_EQ(reader.RowsOfNozzle(nozzle), expected);
  start = 0;
  int64_t got = 0, last_index = -1;
  while (true) {
    NozzleLogRows page;
    int64_t next = 0;
    ASSERT_TRUE(reader.Read(start, 997, nozzle, &page, &next).ok());
    for (const v1::NozzleLogRow& row : page) {
      ASSERT_EQ(row.nozzle(), nozzle);
      // issued_at = 1e-4 i gives the row index back; rows stay in file order.
      const int64_t index = std::llround(row.issued_at() / 1e-4);
      ASSERT_GT(index, last_index);
      ASSERT_TRUE(MessageDifferencer::Equals(row, LogRow(index)));
      last_index = index;
      ++got;
    }
    if (next >= reader.rows()) break;
    ASSERT_EQ(page.size(), 997);  // a short page only at the end
    start = next;
  }
  EXPECT_EQ(got, expected);

  NozzleLogRows none;
  int64_t next = 0;
  EXPECT_EQ(reader.Read(kRows + 1, 10, -1, &none, &next).code(), Status::Code::kInvalidArgument);
  ASSERT_TRUE(reader.Read(kRows, 10, -1, &none, &next).ok());
  EXPECT_EQ(none.size(), 0);
  EXPECT_EQ(next, kRows);
}

TEST(SortingTables, NozzleLogColumnsAreChunkedExtendibleAndTyped) {
  test_util::TempDir dir;
  const std::string path = dir.File("layout.h5");
  WriteWithLog(path, 40000, 16384);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* column : {"nozzle", "particle", "issued_at", "effective_end", "blocked"}) {
    SCOPED_TRACE(column);
    const hid_t d = H5Dopen2(f, (std::string(kNozzleLogGroup) + "/" + column).c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0);
    const hid_t space = H5Dget_space(d);
    hsize_t dims = 0, maxdims = 0;
    ASSERT_EQ(H5Sget_simple_extent_dims(space, &dims, &maxdims), 1);
    EXPECT_EQ(dims, 40000u);
    EXPECT_EQ(maxdims, H5S_UNLIMITED);
    const hid_t dcpl = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
    hsize_t chunk = 0;
    ASSERT_EQ(H5Pget_chunk(dcpl, 1, &chunk), 1);
    EXPECT_EQ(chunk, kNozzleLogChunkRows);
    const hid_t type = H5Dget_type(d);
    const std::string name = column;
    const hid_t expected = name == "nozzle"     ? H5T_STD_I32LE
                           : name == "particle" ? H5T_STD_U32LE
                           : name == "blocked"  ? H5T_STD_U8LE
                                                : H5T_IEEE_F64LE;
    EXPECT_GT(H5Tequal(type, expected), 0);
    H5Tclose(type);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);

  // The generic table reader sees the log as a table too (h5py's read_table does).
  ResultFileReader r;
  ASSERT_TRUE(r.Open(path).ok());
  Table t;
  ASSERT_TRUE(r.ReadTable(kNozzleLogGroup, &t).ok());
  EXPECT_EQ(t.rows(), 40000u);
  EXPECT_EQ(t.FindNumeric("requested_start")->units, "s");
  EXPECT_EQ(t.FindNumeric("nozzle")->units, "1");
  EXPECT_EQ(t.FindNumeric("particle")->values[39999], 19999.0);
  double rows = 0;
  ASSERT_TRUE(r.ReadNumberAttribute(kNozzleLogGroup, "rows", &rows).ok());
  EXPECT_EQ(rows, 40000.0);
}

TEST(SortingTables, NozzleLogRefusals) {
  test_util::TempDir dir;
  const std::string staged = dir.File("r.h5.staged");
  ASSERT_TRUE(WriteResultFile(staged, "j1", "sorting", "{}", SampleSortingResults(1)).ok());
  NozzleLogWriter w;
  ASSERT_TRUE(w.Open(staged, 4).ok());
  NozzleLogRows bad;
  bad.Add()->set_nozzle(4);
  const Status s = w.Append(bad);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("nozzle 4 outside [0, 4)"), std::string::npos) << s.message();
  EXPECT_EQ(w.rows(), 0);

  // A result without a log (another run kind) is NotFound, so the server can say why.
  const std::string other = dir.File("t.h5");
  v1::Results transport;
  transport.mutable_transport();
  ASSERT_TRUE(WriteResultFile(other, "j2", "transport", "{}", transport).ok());
  NozzleLogReader reader;
  EXPECT_EQ(reader.Open(other).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace sorter::storage
