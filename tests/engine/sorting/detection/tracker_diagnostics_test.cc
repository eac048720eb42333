// The tracker's evaluation outputs (issue 18): ended tracks with the truth ids of their
// measurements, gate misses of a confirmed track whose particle jumped out of its gate,
// the per-axis process noise, and Reconfigure keeping the tracks alive.
#include <gtest/gtest.h>

#include "engine/sorting/detection/tracker.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kPeriod = 1.0 / 200.0;

TrackerConfig Config() {
  TrackerConfig c = DefaultTrackerConfig();
  c.x_activation = 0.03;
  c.prior_vx = 1.0;
  return c;
}

Measurement At(uint32_t id, double x, double y) { return Measurement{id, x, y, 0.004, true}; }

TEST(TrackerDiagnostics, EndedTracksNameTheirParticlesAndGateMissesAreCounted) {
  Tracker tracker(Config());
  std::vector<ArrivalPrediction> out;
  // Particle 1 moves at 1 m/s for four frames, then jumps 20 mm sideways (out of any
  // gate) for two frames, then is gone.
  for (int k = 0; k < 4; ++k) tracker.Frame(k * kPeriod, {At(1, -0.08 + 0.005 * k, 0.05)}, &out);
  EXPECT_TRUE(tracker.TakeEndedTracks().empty());
  for (int k = 4; k < 6; ++k) tracker.Frame(k * kPeriod, {At(1, -0.08 + 0.005 * k, 0.07)}, &out);
  EXPECT_EQ(tracker.counters().gate_misses, 2);  // the confirmed track saw its particle twice outside the gate
  for (int k = 6; k < 9; ++k) tracker.Frame(k * kPeriod, {}, &out);
  std::vector<EndedTrack> ended = tracker.TakeEndedTracks();
  ASSERT_EQ(ended.size(), 2u);  // the confirmed track, dropped, and the one the jump began
  for (const EndedTrack& e : ended) EXPECT_EQ(e.truth_ids, std::vector<uint32_t>{1});
  EXPECT_TRUE(tracker.TakeEndedTracks().empty());  // drained
  EXPECT_TRUE(out.empty());
}

TEST(TrackerDiagnostics, ReconfigureKeepsTheTracksAndMovesTheActivationPosition) {
  Tracker tracker(Config());
  std::vector<ArrivalPrediction> out;
  for (int k = 0; k < 3; ++k) tracker.Frame(k * kPeriod, {At(1, -0.02 + 0.005 * k, 0.05)}, &out);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  TrackerConfig moved = Config();
  moved.x_activation = 0.08;
  tracker.Reconfigure(moved);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  for (int k = 3; k < 6; ++k) tracker.Frame(k * kPeriod, {}, &out);
  ASSERT_EQ(out.size(), 1u);
  // Emitted at the first frame past x_detect = 0 (t = 0.025 s at x = 0.005 m), 0.075 m short
  // of the new x_A at 1 m/s.
  EXPECT_NEAR(out[0].arrival_time, 0.025 + 0.075, 1e-6);
}

TEST(TrackerDiagnostics, ProcessNoiseAlongTheBeltActsOnXOnly) {
  const Eigen::Matrix4d q = CvProcessNoise(0.005, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(q(2, 2), 2.0 * 0.005);
  EXPECT_DOUBLE_EQ(q(3, 3), 0.5 * 0.005);
  EXPECT_DOUBLE_EQ(q(0, 2), 2.0 * 0.005 * 0.005 / 2.0);
  EXPECT_EQ(CvProcessNoise(0.005, 0.5), CvProcessNoise(0.005, 0.5, 0.5));
}

}  // namespace
}  // namespace sorter::engine::sorting
