// Tracker configuration: the minimum frame rate and the validation messages that name it.
#include "engine/sorting/detection/tracker_config.h"

#include <gtest/gtest.h>

namespace sorter::engine::sorting {
namespace {

TEST(MinimumFrameRate, TwoFramesWhileTheFastestParticleCrosses) {
  EXPECT_DOUBLE_EQ(MinimumFrameRate(0.10, 3.0), 60.0);  // 2 * 3 / 0.1
  EXPECT_DOUBLE_EQ(MinimumFrameRate(0.05, 2.5), 100.0);
  EXPECT_DOUBLE_EQ(MinimumFrameRate(0.10, 3.0, 3), 90.0);
}

TEST(ValidateTrackerConfig, DefaultsAreValid) {
  EXPECT_TRUE(ValidateTrackerConfig(DefaultTrackerConfig()).ok());
  EXPECT_EQ(DefaultTrackerConfig().frame_rate, 200.0);
  EXPECT_EQ(DefaultTrackerConfig().camera_length, 0.10);
}

TEST(ValidateTrackerConfig, TooLowAFrameRateNamesTheMinimum) {
  TrackerConfig c = DefaultTrackerConfig();
  c.x_activation = 0.1;  // clear of the one-frame lead (3 m/s over 1/60 s = 0.05 m)
  c.frame_rate = 50.0;
  const EngineError e = ValidateTrackerConfig(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(e.message,
            "sorting.tracking.frame_rate: 50 Hz is too low to see a particle 2 times in the 0.1 m camera area at "
            "3 m/s: must be at least 60 Hz");
  c.frame_rate = 60.0;
  EXPECT_TRUE(ValidateTrackerConfig(c).ok());
  c.confirm_hits = 3;  // three frames needed before the particle leaves
  EXPECT_NE(ValidateTrackerConfig(c).message.find("must be at least 90 Hz"), std::string::npos);
}

TEST(ValidateTrackerConfig, MeasurementSigmaComesFromTheCameraNoiseWithAFloor) {
  EXPECT_EQ(DefaultTrackerConfig(DetectionNoise{5e-4, 0.0, 1}).measurement_sigma, 5e-4);
  EXPECT_EQ(DefaultTrackerConfig(DetectionNoise{0.0, 0.0, 1}).measurement_sigma, kMeasurementSigmaFloor);
  TrackerConfig c = DefaultTrackerConfig();
  c.measurement_sigma = 1e-5;
  EXPECT_EQ(ValidateTrackerConfig(c).message, "sorting.tracking.measurement_sigma: must be >= 0.0001 m");
}

TEST(ValidateTrackerConfig, NamesOtherFields) {
  TrackerConfig c = DefaultTrackerConfig();
  c.process_noise = 0.0;
  EXPECT_EQ(ValidateTrackerConfig(c).message, "sorting.tracking.process_noise: must be > 0");
  c = DefaultTrackerConfig();
  c.max_missed = 0;
  EXPECT_EQ(ValidateTrackerConfig(c).message, "sorting.tracking.max_missed: must be >= 1");
  c = DefaultTrackerConfig();
  c.x_activation = 0.0;
  EXPECT_EQ(ValidateTrackerConfig(c).message, "sorting.tracking.x_activation: must be > 0 (after the belt edge)");
  c = DefaultTrackerConfig();
  c.x_activation = 0.01;  // closer than the 15 mm a 3 m/s particle travels in a 5 ms frame
  EXPECT_EQ(ValidateTrackerConfig(c).message,
            "sorting.tracking.x_activation: must lie more than 0.015 m (one frame at max_particle_velocity) past "
            "x_detect");
}

}  // namespace
}  // namespace sorter::engine::sorting
