// The shadow predictions in a sorting result file (storage/FORMAT.md "Sorting results":
// /sorting/predictions and /sorting/prediction_summary): written and read back field for
// field (NaN truth included) with their units, and absent when the run had them off.
#include <google/protobuf/util/field_comparator.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <limits>

#include "storage/result_file.h"
#include "storage/result_tables.h"
#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

v1::Results WithPredictions() {
  v1::Results r;
  r.mutable_provenance()->set_engine_version("test");
  v1::SortingResult* so = r.mutable_sorting();
  so->add_summary()->set_model("line_scan");
  for (const char* model : {"line_scan", "tracking", "ideal_constant_velocity"}) {
    v1::SortingPredictionSummaryRow* s = so->add_prediction_summary();
    s->set_model(model);
    s->set_predictions(180);
    s->set_with_truth(161);
    s->set_particles(179);
    s->set_mean_abs_time_error_ms(0.218);
    s->set_rms_time_error_ms(0.376);
    s->set_p95_abs_time_error_ms(0.732);
    s->set_mean_abs_y_error_mm(0.384);
    s->set_rms_y_error_mm(1.108);
    s->set_p95_abs_y_error_mm(kNaN);
    s->set_y_error_over_half_pitch_share(0.006);
    if (std::string(model) == "tracking") {
      s->set_camera_particles(203);
      s->set_tracks_started(196);
      s->set_tracks_per_particle_mean(1.039);
      s->set_tracks_per_particle_max(2);
      s->set_fragmented_particles(8);
      s->set_gate_misses(24);
      s->set_association_errors(1);
      s->set_never_tracked(2);
    }
  }
  for (int i = 0; i < 3; ++i) {
    v1::SortingPredictionRow* p = so->add_predictions();
    p->set_particle(100 + i);
    p->set_material("sand_lime_brick");
    p->set_model(i == 1 ? "tracking" : "line_scan");
    p->set_fired(i != 1);
    p->set_track_id(i == 1 ? 77 : 0);
    p->set_detect_time(1.2 + i);
    p->set_predicted_time(1.25 + i);
    p->set_predicted_y(0.071);
    p->set_true_time(i == 2 ? kNaN : 1.2502 + i);
    p->set_true_y(i == 2 ? kNaN : 0.0705);
    p->set_time_error(i == 2 ? kNaN : -2e-4);
    p->set_y_error(i == 2 ? kNaN : 5e-4);
  }
  return r;
}

TEST(SortingPredictionTables, RoundTripFieldForFieldWithUnits) {
  test_util::TempDir dir;
  const std::string path = dir.File("p.h5");
  const v1::Results written = WithPredictions();
  ASSERT_TRUE(WriteResultFile(path, "j1", "sorting", "{}", written).ok());
  v1::Results read;
  const Status s = ReadResultFile(path, &read);
  ASSERT_TRUE(s.ok()) << s.ToString();
  google::protobuf::util::MessageDifferencer diff;
  google::protobuf::util::DefaultFieldComparator comparator;
  comparator.set_float_comparison(google::protobuf::util::DefaultFieldComparator::EXACT);
  comparator.set_treat_nan_as_equal(true);
  diff.set_field_comparator(&comparator);
  std::string report;
  diff.ReportDifferencesToString(&report);
  EXPECT_TRUE(diff.Compare(written.sorting(), read.sorting())) << report;

  ResultFileReader r;
  ASSERT_TRUE(r.Open(path).ok());
  Table rows, summary;
  ASSERT_TRUE(r.ReadTable("/sorting/predictions", &rows).ok());
  ASSERT_TRUE(r.ReadTable("/sorting/prediction_summary", &summary).ok());
  EXPECT_EQ(rows.rows(), 3u);
  EXPECT_EQ(rows.FindNumeric("predicted_time")->units, "s");
  EXPECT_EQ(rows.FindNumeric("true_y")->units, "m");
  EXPECT_EQ(rows.FindNumeric("y_error")->units, "m");
  EXPECT_NE(rows.FindText("model"), nullptr);
  EXPECT_EQ(summary.rows(), 3u);
  EXPECT_EQ(summary.FindNumeric("rms_time_error_ms")->units, "ms");
  EXPECT_EQ(summary.FindNumeric("p95_abs_y_error_mm")->units, "mm");
  EXPECT_EQ(summary.FindNumeric("gate_misses")->units, "1");
}

TEST(SortingPredictionTables, AbsentWhenTheRunHadNone) {
  test_util::TempDir dir;
  const std::string path = dir.File("n.h5");
  v1::Results written;
  written.mutable_provenance()->set_engine_version("test");
  written.mutable_sorting()->add_summary()->set_model("tracking");
  ASSERT_TRUE(WriteResultFile(path, "j1", "sorting", "{}", written).ok());
  v1::Results read;
  ASSERT_TRUE(ReadResultFile(path, &read).ok());
  EXPECT_EQ(read.sorting().prediction_summary_size(), 0);
  EXPECT_EQ(read.sorting().predictions_size(), 0);
  ResultFileReader r;
  ASSERT_TRUE(r.Open(path).ok());
  Table t;
  EXPECT_FALSE(r.ReadTable("/sorting/predictions", &t).ok());
}

}  // namespace
}  // namespace sorter::storage
