// The tracking model against the line scan and ICV on synthetic streams (PHYSICS.md §5):
// a few hundred particles with v_x ~ N(1.2, 0.15) m/s and v_y ~ N(0, 0.05) m/s, camera
// noise 0.5 mm. With a small random velocity change per frame the tracker, which measures
// each particle's own velocity, predicts t_A and y_A at x_A = 0.03 m better than the line
// scan with v̄ = the mean; with truly constant velocities it comes close to ICV, which is
// given the exact velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/sorting/detection/icv_predictor.h"
#include "engine/sorting/detection/line_scan_predictor.h"
#include "synthetic_stream.h"

namespace sorter::engine::sorting {
namespace {

using synthetic::ArrivalErrors;
using synthetic::Crossing;
using synthetic::CrossingOf;
using synthetic::MakeStream;
using synthetic::RunTracker;
using synthetic::ScoreArrivals;
using synthetic::StreamSpec;
using synthetic::SyntheticParticle;

constexpr double kNoiseSigma = 0.5e-3;  // m, the camera noise of the brief
constexpr double kXActivation = 0.03;   // m

struct ModelErrors {
  ArrivalErrors tracking, line_scan, icv;
  long long dropped = 0;
};

ModelErrors RunModels(const StreamSpec& spec) {
  const DetectionNoise noise{kNoiseSigma, 0.0, 11};
  TrackerConfig config = DefaultTrackerConfig(noise);
  config.x_activation = kXActivation;
  config.prior_vx = spec.vx_mean;
  EXPECT_TRUE(ValidateTrackerConfig(config).ok());
  const double period = 1.0 / config.frame_rate;
  const std::vector<SyntheticParticle> stream = MakeStream(spec, config, kXActivation + 0.01);

  Tracker tracker(config);
  ModelErrors e;
  e.tracking = ScoreArrivals(stream, RunTracker(stream, noise, &tracker), kXActivation, period);
  e.dropped = tracker.counters().dropped;

  // Line scan and ICV at the end of the camera area, with the same camera noise on y.
  const LineScanPredictor line{config.x_detect, kXActivation, spec.vx_mean};
  const IcvPredictor icv{config.x_detect, kXActivation};
  std::mt19937_64 rng(noise.seed + 1);
  std::vector<ArrivalPrediction> line_out, icv_out;
  for (const SyntheticParticle& p : stream) {
    const Crossing c = CrossingOf(p, config.x_detect, period);
    Measurement m{p.id, config.x_detect, c.y, p.y_extent, p.reject};
    ApplyNoise(noise, &m, &rng);
    line_out.push_back(line.Predict(c.time, m));
    icv_out.push_back(*icv.Predict(c.time, m, c.velocity.x(), c.velocity.y()));
  }
  e.line_scan = ScoreArrivals(stream, line_out, kXActivation, period);
  e.icv = ScoreArrivals(stream, icv_out, kXActivation, period);
  std::printf("tracking: rms t %.3f ms, y %.3f mm (%d scored, %d duplicates, %lld dropped)\n",
              1e3 * e.tracking.rms_time, 1e3 * e.tracking.rms_y, e.tracking.scored, e.tracking.duplicates, e.dropped);
  std::printf("line scan: rms t %.3f ms, y %.3f mm; icv: rms t %.3f ms, y %.3f mm\n", 1e3 * e.line_scan.rms_time,
              1e3 * e.line_scan.rms_y, 1e3 * e.icv.rms_time, 1e3 * e.icv.rms_y);
  return e;
}

TEST(TrackerAccuracy, BeatsLineScanWhenVelocitiesWander) {
  StreamSpec spec;
  spec.step_sigma = 0.005;  // m/s per frame: about 0.02 m/s over the ~17 frames in the area
  const ModelErrors e = RunModels(spec);
  // Every particle is predicted once: the stream is sparse enough for clean association.
  EXPECT_EQ(e.tracking.scored, spec.particles);
  EXPECT_EQ(e.tracking.duplicates, 0);
  EXPECT_LT(e.tracking.rms_time, e.line_scan.rms_time);
  EXPECT_LT(e.tracking.rms_y, e.line_scan.rms_y);
  // And clearly so, not by a coin flip: the line scan's error comes from the 0.15 m/s
  // spread of v_x and the 0.05 m/s of v_y, which the tracker measures.
  EXPECT_LT(e.tracking.rms_time, 0.5 * e.line_scan.rms_time);
  EXPECT_LT(e.tracking.rms_y, 0.5 * e.line_scan.rms_y);
}

TEST(TrackerAccuracy, ComesCloseToIcvAtConstantVelocity) {
  StreamSpec spec;
  spec.step_sigma = 0.0;
  const ModelErrors e = RunModels(spec);
  EXPECT_EQ(e.tracking.scored, spec.particles);
  EXPECT_EQ(e.tracking.duplicates, 0);
  EXPECT_LT(e.icv.rms_time, 1e-12);  // exact velocity and crossing time: only rounding
  // ICV's y error is the camera noise of its single look (0.5 mm); the tracker, averaging
  // ~17 looks but estimating the velocity, must be within 10 % of it.
  EXPECT_LT(e.tracking.rms_y, 1.1 * e.icv.rms_y);
  // In time the tracker must close at least 80 % of the gap from the line scan to ICV,
  // and stay below a tenth of the 5 ms frame period.
  EXPECT_LT(e.tracking.rms_time - e.icv.rms_time, 0.2 * (e.line_scan.rms_time - e.icv.rms_time));
  EXPECT_LT(e.tracking.rms_time, 0.5e-3);
}

}  // namespace
}  // namespace sorter::engine::sorting
