// The shadow-prediction recorder (engine/sorting/run/shadow_predictions.h) against hand
// values: predictions paired with their particle's crossing of x_A, the per-model |error|
// statistics (mean, RMS, interpolated 95th percentile, share above half a pitch), and the
// tracker's diagnostics from ended tracks.
#include "engine/sorting/run/shadow_predictions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::sorting {
namespace {

ArrivalPrediction Prediction(uint32_t particle, double t, double y, uint64_t track = 0) {
  ArrivalPrediction p;
  p.particle = particle;
  p.track_id = track;
  p.detect_time = t - 0.05;
  p.arrival_time = t;
  p.y_at_arrival = y;
  return p;
}

TEST(ShadowPredictions, PairsPredictionsWithTheirCrossingAndSummarisesPerModel) {
  ShadowPredictions s;
  // Line scan: errors (+1 ms, +1 mm), (-3 ms, -3 mm); particle 3 never crosses x_A.
  s.Record(SortingModelKind::kLineScan, true, Prediction(1, 1.001, 0.051), "sand_lime_brick");
  s.Record(SortingModelKind::kLineScan, true, Prediction(2, 1.997, 0.067), "sand_lime_brick");
  s.Record(SortingModelKind::kLineScan, true, Prediction(3, 2.5, 0.02), "brick");
  // Tracking, not firing: (0, +0.5 mm) and (+2 ms, 0).
  s.Record(SortingModelKind::kTracking, false, Prediction(1, 1.0, 0.0505, 7), "sand_lime_brick");
  s.Record(SortingModelKind::kTracking, false, Prediction(2, 2.002, 0.070, 8), "sand_lime_brick");
  s.NoteArrival(1, 1.0, 0.050);
  s.NoteArrival(2, 2.0, 0.070);
  s.NoteArrival(2, 2.5, 0.090);  // a second crossing (bounced back): the first counts
  std::vector<PredictionRow> rows;
  std::vector<PredictionSummaryRow> summary;
  s.Finish(2.5e-3, 0, 0, &rows, &summary);

  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].model, "line_scan");
  EXPECT_TRUE(rows[0].fired);
  EXPECT_EQ(rows[0].material, "sand_lime_brick");
  EXPECT_DOUBLE_EQ(rows[0].true_time, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].true_y, 0.050);
  EXPECT_NEAR(rows[0].time_error, 1e-3, 1e-12);
  EXPECT_NEAR(rows[0].y_error, 1e-3, 1e-12);
  EXPECT_NEAR(rows[1].time_error, -3e-3, 1e-12);
  EXPECT_TRUE(std::isnan(rows[2].true_time));
  EXPECT_TRUE(std::isnan(rows[2].y_error));
  EXPECT_EQ(rows[3].track_id, 7u);
  EXPECT_FALSE(rows[3].fired);

  ASSERT_EQ(summary.size(), 3u);
  const PredictionSummaryRow& ls = summary[0];
  EXPECT_EQ(ls.model, "line_scan");
  EXPECT_EQ(ls.predictions, 3);
  EXPECT_EQ(ls.with_truth, 2);
  EXPECT_EQ(ls.particles, 3);
  EXPECT_NEAR(ls.mean_abs_time_error_ms, 2.0, 1e-9);        // (1 + 3) / 2
  EXPECT_NEAR(ls.rms_time_error_ms, std::sqrt(5.0), 1e-9);  // sqrt((1 + 9) / 2)
  EXPECT_NEAR(ls.p95_abs_time_error_ms, 2.9, 1e-9);         // 1 + 0.95 (3 - 1)
  EXPECT_NEAR(ls.mean_abs_y_error_mm, 2.0, 1e-9);
  EXPECT_NEAR(ls.y_error_over_half_pitch_share, 0.5, 1e-12);  // 3 mm > 2.5 mm, 1 mm not
  const PredictionSummaryRow& tr = summary[1];
  EXPECT_EQ(tr.model, "tracking");
  EXPECT_EQ(tr.with_truth, 2);
  EXPECT_NEAR(tr.mean_abs_time_error_ms, 1.0, 1e-9);
  EXPECT_NEAR(tr.rms_y_error_mm, std::sqrt(0.125), 1e-9);  // sqrt(0.25 / 2)
  EXPECT_NEAR(tr.y_error_over_half_pitch_share, 0.0, 1e-12);
  const PredictionSummaryRow& icv = summary[2];
  EXPECT_EQ(icv.model, "ideal_constant_velocity");
  EXPECT_EQ(icv.predictions, 0);
  EXPECT_TRUE(std::isnan(icv.rms_time_error_ms));
  EXPECT_TRUE(std::isnan(icv.y_error_over_half_pitch_share));
}

TEST(ShadowPredictions, TrackerDiagnosticsCountFragmentsMixesAndUntracked) {
  ShadowPredictions s;
  for (uint32_t id : {1u, 2u, 3u, 4u}) s.NoteCameraParticle(id);
  // Particle 1 in two tracks (fragmented), track 3 mixed 2 and 3, particle 4 in none.
  s.NoteEndedTracks({{1, {1}}, {2, {1}}, {3, {2, 3}}});
  s.Record(SortingModelKind::kTracking, true, Prediction(1, 1.0, 0.05, 2), "sand_lime_brick");
  s.Record(SortingModelKind::kTracking, true, Prediction(2, 1.1, 0.06, 3), "sand_lime_brick");
  s.NoteArrival(1, 1.0, 0.05);
  s.NoteArrival(2, 1.1, 0.06);
  s.NoteArrival(3, 1.2, 0.07);  // crossed x_A, only in the mixed track that named 2
  // Particle 4 never reached x_A (still on the belt): not counted as never tracked.
  std::vector<PredictionRow> rows;
  std::vector<PredictionSummaryRow> summary;
  s.Finish(2.5e-3, 5, 9, &rows, &summary);
  const PredictionSummaryRow& t = summary[1];
  EXPECT_EQ(t.camera_particles, 4);
  EXPECT_EQ(t.tracks_started, 9);
  EXPECT_EQ(t.gate_misses, 5);
  EXPECT_NEAR(t.tracks_per_particle_mean, 1.0, 1e-12);  // (2 + 1 + 1 + 0) / 4
  EXPECT_EQ(t.tracks_per_particle_max, 2);
  EXPECT_EQ(t.fragmented_particles, 1);
  EXPECT_EQ(t.association_errors, 1);
  EXPECT_EQ(t.never_tracked, 1);
  EXPECT_EQ(summary[0].camera_particles, 0);  // diagnostics only in the tracking row
}

TEST(ShadowPredictions, StateRoundTrips) {
  ShadowPredictions s;
  s.Record(SortingModelKind::kIdealConstantVelocity, false, Prediction(5, 1.5, 0.03), "brick");
  s.NoteArrival(5, 1.4995, 0.0301);
  s.NoteCameraParticle(5);
  s.NoteEndedTracks({{4, {5, 6}}});
  StateWriter w("shadow-test");
  s.SaveState(&w);
  const std::string bytes = w.Finish();
  StateReader r;
  ASSERT_TRUE(StateReader::Open(bytes, "shadow-test", &r).ok());
  ShadowPredictions loaded;
  ASSERT_TRUE(loaded.LoadState(&r));
  ASSERT_TRUE(r.Finish().ok());
  std::vector<PredictionRow> a, b;
  std::vector<PredictionSummaryRow> sa, sb;
  s.Finish(2.5e-3, 0, 1, &a, &sa);
  loaded.Finish(2.5e-3, 0, 1, &b, &sb);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].material, b[0].material);
  EXPECT_EQ(a[0].time_error, b[0].time_error);
  EXPECT_EQ(a[0].y_error, b[0].y_error);
  EXPECT_EQ(sa[1].association_errors, sb[1].association_errors);
  EXPECT_EQ(sa[1].camera_particles, sb[1].camera_particles);
}

}  // namespace
}  // namespace sorter::engine::sorting
