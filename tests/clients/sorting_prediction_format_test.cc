// `sorterctl results` of a sorting job with shadow predictions: the per-model prediction
// error table (the firing model starred, NaN as "-") and the tracker's diagnostics line.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "clients/sorterctl/sorting_format.h"
#include "tests/clients/table_text.h"

namespace sorter::cli {
namespace {

v1::SortingResult WithPredictions() {
  v1::SortingResult so;
  so.add_summary()->set_model("line_scan");
  const struct {
    const char* model;
    double rms_t;
  } models[] = {{"line_scan", 1.8204}, {"tracking", 0.3761}, {"ideal_constant_velocity", 0.1594}};
  for (const auto& m : models) {
    v1::SortingPredictionSummaryRow* s = so.add_prediction_summary();
    s->set_model(m.model);
    s->set_predictions(183);
    s->set_with_truth(161);
    s->set_mean_abs_time_error_ms(0.5 * m.rms_t);
    s->set_rms_time_error_ms(m.rms_t);
    s->set_p95_abs_time_error_ms(2.0 * m.rms_t);
    s->set_mean_abs_y_error_mm(0.384);
    s->set_rms_y_error_mm(1.108);
    s->set_p95_abs_y_error_mm(std::numeric_limits<double>::quiet_NaN());
    s->set_y_error_over_half_pitch_share(0.137);
  }
  v1::SortingPredictionSummaryRow* t = so.mutable_prediction_summary(1);
  t->set_camera_particles(203);
  t->set_tracks_started(196);
  t->set_tracks_per_particle_mean(1.0394);
  t->set_tracks_per_particle_max(2);
  t->set_fragmented_particles(8);
  t->set_gate_misses(24);
  t->set_association_errors(1);
  t->set_never_tracked(0);
  return so;
}

TEST(SortingPredictionFormat, TableOfErrorsPerModelAndTrackerLine) {
  const std::string text = FormatSortingTables(WithPredictions());
  const std::vector<std::vector<std::string>> rows = TableRows(
      text, "sorting predictions (every model on the same particles, errors at x_A; * fired the valves)");
  ASSERT_EQ(rows.size(), 3u) << text;
  // model [*] n with-truth |dt| mean rms p95 [ms] |dy| mean rms p95 [mm] share [%]
  EXPECT_EQ(rows[0], (std::vector<std::string>{"line_scan", "*", "183", "161", "0.910", "1.820", "3.641", "0.384",
                                               "1.108", "-", "13.7"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"tracking", "183", "161", "0.188", "0.376", "0.752", "0.384", "1.108",
                                               "-", "13.7"}));
  EXPECT_EQ(rows[2][0], "ideal_constant_velocity");
  EXPECT_NE(text.find("tracker: 203 particles seen, 196 tracks started, 1.039 tracks per particle (max 2), 8 "
                      "fragmented, 24 gate misses, 1 association errors, 0 never tracked\n"),
            std::string::npos)
      << text;
}

TEST(SortingPredictionFormat, NoTableWithoutShadowPredictions) {
  v1::SortingResult so;
  so.add_summary()->set_model("tracking");
  EXPECT_EQ(FormatSortingTables(so).find("sorting predictions"), std::string::npos);
}

}  // namespace
}  // namespace sorter::cli
