// line_scan and ICV predictions against exact arithmetic, and their validation. The
// positions are binary fractions so that x_A - x_d is exact.
#include <gtest/gtest.h>

#include "engine/sorting/detection/icv_predictor.h"
#include "engine/sorting/detection/line_scan_predictor.h"

namespace sorter::engine::sorting {
namespace {

const Measurement kSeen{42, -0.0625, 0.0375, 0.008, true};

TEST(LineScanPredictor, AssumesTheMeanVelocityAndNoCrossMotion) {
  const LineScanPredictor line{-0.0625, 0.0625, 1.25};
  const ArrivalPrediction p = line.Predict(2.0, kSeen);
  EXPECT_EQ(p.particle, 42u);
  EXPECT_EQ(p.track_id, 0u);
  EXPECT_TRUE(p.reject);
  EXPECT_EQ(p.detect_time, 2.0);
  EXPECT_DOUBLE_EQ(p.arrival_time, 2.1);  // 0.125 m at 1.25 m/s
  EXPECT_EQ(p.y_at_arrival, 0.0375);
  EXPECT_EQ(p.y_extent, 0.008);
  EXPECT_EQ(p.vx, 1.25);
  EXPECT_EQ(p.vy, 0.0);
}

TEST(LineScanPredictor, IgnoresTheMeasuredXAtTheLine) {
  const LineScanPredictor line{-0.0625, 0.0625, 1.25};
  Measurement off_line = kSeen;
  off_line.x = -0.05;
  EXPECT_EQ(line.Predict(2.0, off_line).arrival_time, line.Predict(2.0, kSeen).arrival_time);
}

TEST(IcvPredictor, UsesTheExactVelocity) {
  const IcvPredictor icv{-0.0625, 0.0625};
  const std::optional<ArrivalPrediction> p = icv.Predict(2.0, kSeen, 2.5, -0.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->particle, 42u);
  EXPECT_EQ(p->track_id, 0u);
  EXPECT_DOUBLE_EQ(p->arrival_time, 2.05);           // 0.125 m at 2.5 m/s
  EXPECT_DOUBLE_EQ(p->y_at_arrival, 0.0375 - 0.025);  // -0.5 m/s for 0.05 s
  EXPECT_EQ(p->vx, 2.5);
  EXPECT_EQ(p->vy, -0.5);
  EXPECT_EQ(p->y_extent, 0.008);
}

TEST(IcvPredictor, NoPredictionWithoutForwardVelocity) {
  const IcvPredictor icv{-0.0625, 0.0625};
  EXPECT_FALSE(icv.Predict(2.0, kSeen, 0.0, 0.1).has_value());
  EXPECT_FALSE(icv.Predict(2.0, kSeen, -1.0, 0.1).has_value());
}

TEST(PredictorValidation, NamesTheField) {
  EXPECT_TRUE(ValidateLineScanPredictor(LineScanPredictor{}).ok());
  EXPECT_TRUE(ValidateIcvPredictor(IcvPredictor{}).ok());
  EngineError e = ValidateLineScanPredictor({-0.005, 0.03, 0.0});
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(e.message, "sorting.line_scan.mean_particle_velocity: must be > 0");
  e = ValidateLineScanPredictor({0.01, 0.03, 1.2});
  EXPECT_EQ(e.message, "sorting.line_scan.x_detect: must be <= 0 (on the belt)");
  e = ValidateIcvPredictor({-0.005, -0.001});
  EXPECT_EQ(e.message, "sorting.icv.x_activation: must be > 0 (after the belt edge)");
}

}  // namespace
}  // namespace sorter::engine::sorting
