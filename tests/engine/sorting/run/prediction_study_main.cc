// The full-size prediction study of issue 18, shortened: a pure sand-lime brick (reject)
// stream at 100 g/s on the full belt (scenarios/study_sorting_models.json's scene), one
// belt velocity, and the shadow predictions' per-model error table with the tracker's
// diagnostics. Not a test: a driver for measuring the tracker (README "The sorting run").
//
//   prediction_study <belt velocity m/s> [duration s = 1.5] [warm-up s = 1.0] [model = tracking]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

using namespace sorter::engine::sorting;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: prediction_study <v_belt> [duration] [warmup] [line_scan|tracking|icv]\n");
    return 2;
  }
  SortingRunConfig c = sorter::engine::sorting::testing::TestSortingConfig(std::atof(argv[1]), 1.0);
  c.materials.erase(c.materials.begin());  // pure reject stream
  c.materials[0].mass_fraction = 1.0;
  c.mass_flow = 0.1;
  c.duration = argc > 2 ? std::atof(argv[2]) : 1.5;
  c.warmup = argc > 3 ? std::atof(argv[3]) : 1.0;
  const std::string model = argc > 4 ? argv[4] : "tracking";
  c.model = model == "line_scan" ? SortingModelKind::kLineScan
            : model == "icv"     ? SortingModelKind::kIdealConstantVelocity
                                 : SortingModelKind::kTracking;
  c.seed = 3;
  c.threads = 2;
  c.recheck_sample = 0;
  // PREDICTION_NOISE: the camera's position noise (m), for the tracker's robustness.
  if (const char* noise = std::getenv("PREDICTION_NOISE")) c.detection.position_noise = std::atof(noise);
  // PREDICTION_SHADOW=0: shadow predictions off (to time what they cost).
  if (const char* shadow = std::getenv("PREDICTION_SHADOW")) c.shadow_predictions = std::atoi(shadow) != 0;
  // PREDICTION_SIGMA: the tracker's assumed measurement noise (m).
  if (const char* sigma = std::getenv("PREDICTION_SIGMA")) c.detection.tracking_measurement_sigma = std::atof(sigma);
  SortingRunResult r;
  if (const sorter::engine::EngineError e = RunSorting(c, sorter::engine::NullObserver(), &r); !e.ok()) {
    std::fprintf(stderr, "%s\n", e.message.c_str());
    return 1;
  }
  for (const RateRow& row : r.rates) {
    std::printf("%s: rate %.3f [%.3f, %.3f] n=%lld\n", row.particle_class.c_str(), row.rate, row.rate_lo,
                row.rate_hi, row.with_fate);
  }
  std::printf("v=%.2f model %s, v_line %.3f, x_A %.4f, wall %.0f s\n", c.geometry.belt_velocity,
              r.summary.model.c_str(), r.summary.measured_particle_velocity, r.summary.arrangement.activation_x,
              r.summary.wall_time_seconds);
  std::printf("%-24s %6s %6s | %7s %7s %7s | %7s %7s %7s | %6s\n", "model", "n", "truth", "|dt|ms", "rms", "p95",
              "|dy|mm", "rms", "p95", ">2.5mm");
  for (const PredictionSummaryRow& s : r.prediction_summary) {
    std::printf("%-24s %6lld %6lld | %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f | %6.3f\n", s.model.c_str(),
                s.predictions, s.with_truth, s.mean_abs_time_error_ms, s.rms_time_error_ms, s.p95_abs_time_error_ms,
                s.mean_abs_y_error_mm, s.rms_y_error_mm, s.p95_abs_y_error_mm, s.y_error_over_half_pitch_share);
  }
  if (r.prediction_summary.size() < 3) return 0;
  const PredictionSummaryRow& t = r.prediction_summary[1];
  std::printf("tracker: camera particles %lld, tracks started %lld, tracks/particle %.3f (max %lld), fragmented %lld, "
              "gate misses %lld, association errors %lld, never tracked %lld\n",
              t.camera_particles, t.tracks_started, t.tracks_per_particle_mean, t.tracks_per_particle_max,
              t.fragmented_particles, t.gate_misses, t.association_errors, t.never_tracked);
  if (const char* dump = std::getenv("PREDICTION_DUMP")) {
    FILE* f = std::fopen(dump, "w");
    std::fprintf(f, "particle,model,track,detect,pred_t,pred_y,true_t,true_y,dt,dy\n");
    for (const PredictionRow& p : r.predictions) {
      std::fprintf(f, "%u,%s,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%.6g\n", p.particle, p.model.c_str(),
                   static_cast<unsigned long long>(p.track_id), p.detect_time, p.predicted_time, p.predicted_y,
                   p.true_time, p.true_y, p.time_error, p.y_error);
    }
    std::fclose(f);
  }
  return 0;
}
