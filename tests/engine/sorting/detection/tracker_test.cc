// The tracker's life cycle and association: one particle is tracked, confirmed and emitted
// once with the right prediction; lost particles and stray measurements are dropped and
// counted; crossing paths and particles 3 mm apart keep their identities (every track's
// measurements come from one particle, and each prediction belongs to the right one);
// runs are deterministic.
#include "engine/sorting/detection/tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_stream.h"

namespace sorter::engine::sorting {
namespace {

using synthetic::Crossing;
using synthetic::CrossingOf;
using synthetic::MakeParticle;
using synthetic::SyntheticParticle;

constexpr double kPeriod = 1.0 / 200.0;

TrackerConfig Config(double sigma) {
  TrackerConfig c = DefaultTrackerConfig(DetectionNoise{sigma, 0.0, 1});
  c.x_activation = 0.03;
  return c;
}

SyntheticParticle Straight(uint32_t id, int first_frame, Eigen::Vector2d start, Eigen::Vector2d v) {
  std::mt19937_64 unused(0);
  return MakeParticle(id, first_frame, start, v, 0.0, kPeriod, 0.05, &unused);
}

// Runs the stream; *exchanged (if given) counts the frames after which some track holds
// measurements of two particles.
std::vector<ArrivalPrediction> RunFrames(const std::vector<SyntheticParticle>& stream, double sigma, uint64_t seed,
                                   Tracker* tracker, int* exchanged = nullptr) {
  const TrackerConfig& c = tracker->config();
  std::mt19937_64 rng(seed);
  std::vector<ArrivalPrediction> out;
  for (int frame = 0; frame < 200; ++frame) {
    std::vector<Measurement> in_area;
    for (const SyntheticParticle& p : stream) {
      const int n = frame - p.first_frame;
      if (n < 0 || n >= static_cast<int>(p.position.size())) continue;
      const Eigen::Vector2d& x = p.position[n];
      if (x.x() < c.x_detect - c.camera_length || x.x() > c.x_detect) continue;
      Measurement m{p.id, x.x(), x.y(), p.y_extent, p.reject};
      ApplyNoise(DetectionNoise{sigma, 0.0, seed}, &m, &rng);
      in_area.push_back(m);
    }
    tracker->Frame(frame * kPeriod, in_area, &out);
    for (const Track& t : tracker->tracks()) {
      if (exchanged != nullptr && t.MajorityTruthHits() != t.hits()) {
        ++*exchanged;
        break;
      }
    }
  }
  return out;
}

// Each particle is predicted exactly once (by the track whose measurements were mostly its
// own), and that prediction lies close to its own truth.
void ExpectOnePredictionEach(const std::vector<SyntheticParticle>& stream, const std::vector<ArrivalPrediction>& out,
                             double x_activation, double tolerance_y, double tolerance_t) {
  ASSERT_EQ(out.size(), stream.size());
  for (const SyntheticParticle& p : stream) {
    int found = 0;
    for (const ArrivalPrediction& a : out) {
      if (a.particle != p.id) continue;
      ++found;
      const Crossing truth = CrossingOf(p, x_activation, kPeriod);
      EXPECT_NEAR(a.y_at_arrival, truth.y, tolerance_y) << "particle " << p.id;
      EXPECT_NEAR(a.arrival_time, truth.time, tolerance_t) << "particle " << p.id;
    }
    EXPECT_EQ(found, 1) << "particle " << p.id;
  }
}

// Identities of two particles over 100 draws of the camera noise: every draw must give
// each particle its own prediction; returns in how many draws some frame's measurements
// were exchanged between the tracks (and recovered from).
int ExpectIdentitiesKept(const SyntheticParticle& a, const SyntheticParticle& b, double tolerance_y) {
  int draws_with_exchange = 0;
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    SCOPED_TRACE(seed);
    Tracker tracker(Config(0.5e-3));
    int exchanged = 0;
    const std::vector<ArrivalPrediction> out = RunFrames({a, b}, 0.5e-3, seed, &tracker, &exchanged);
    ExpectOnePredictionEach({a, b}, out, 0.03, tolerance_y, 2e-3);
    if (out.size() == 2) {
      EXPECT_NE(out[0].track_id, out[1].track_id);
    }
    draws_with_exchange += exchanged > 0;
  }
  return draws_with_exchange;
}

TEST(Tracker, OneParticleIsConfirmedAndEmittedOnce) {
  const TrackerConfig c = Config(0.0);  // perfect detection: sigma at its floor
  Tracker tracker(c);
  SyntheticParticle p = Straight(17, 0, {-0.1003, 0.05}, {1.3, 0.02});
  p.y_extent = 0.006;
  const std::vector<ArrivalPrediction> out = RunFrames({p}, 0.0, 1, &tracker);
  ASSERT_EQ(out.size(), 1u);
  const ArrivalPrediction& a = out[0];
  EXPECT_EQ(a.particle, 17u);
  EXPECT_EQ(a.track_id, 1u);
  EXPECT_TRUE(a.reject);
  EXPECT_DOUBLE_EQ(a.y_extent, 0.006);  // the mean of equal extents
  // Emitted at the first frame whose prediction lies past x_detect = 0.
  const Crossing edge = CrossingOf(p, c.x_detect, kPeriod);
  EXPECT_EQ(a.detect_time, std::ceil(edge.time / kPeriod) * kPeriod);
  // From the prior (1.2, 0) the filter converges over the ~16 frames in view: within 1e-4
  // of the true velocity, which puts the arrival within a microsecond and micrometre.
  EXPECT_NEAR(a.vx, 1.3, 1e-4);
  EXPECT_NEAR(a.vy, 0.02, 1e-4);
  const Crossing truth = CrossingOf(p, c.x_activation, kPeriod);
  EXPECT_NEAR(a.arrival_time, truth.time, 1e-6);
  EXPECT_NEAR(a.y_at_arrival, truth.y, 1e-6);
  const TrackerCounters& n = tracker.counters();
  EXPECT_EQ(n.started, 1);
  EXPECT_EQ(n.confirmed, 1);
  EXPECT_EQ(n.emitted, 1);
  EXPECT_EQ(n.dropped, 0);
  EXPECT_EQ(n.left_unconfirmed, 0);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, ZeroVelocityStartAlsoConverges) {
  TrackerConfig c = Config(0.0);
  c.start = TrackStart::kZeroVelocity;
  Tracker tracker(c);
  const SyntheticParticle p = Straight(3, 0, {-0.1003, 0.05}, {1.3, 0.02});
  const std::vector<ArrivalPrediction> out = RunFrames({p}, 0.0, 1, &tracker);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].arrival_time, CrossingOf(p, c.x_activation, kPeriod).time, 1e-6);
}

TEST(Tracker, LostParticleIsDroppedAfterMaxMissedFrames) {
  Tracker tracker(Config(0.0));
  std::vector<ArrivalPrediction> out;
  for (int k = 0; k < 5; ++k) tracker.Frame(k * kPeriod, {{1, -0.09 + 0.006 * k, 0.05, 0.005, true}}, &out);
  EXPECT_EQ(tracker.counters().confirmed, 1);
  for (int k = 5; k < 7; ++k) tracker.Frame(k * kPeriod, {}, &out);
  EXPECT_EQ(tracker.tracks().size(), 1u);  // two misses: still kept
  tracker.Frame(7 * kPeriod, {}, &out);
  EXPECT_TRUE(tracker.tracks().empty());  // the third
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tracker.counters().dropped, 1);
  EXPECT_EQ(tracker.counters().dropped_confirmed, 1);
  EXPECT_EQ(tracker.counters().emitted, 0);
}

TEST(Tracker, StrayMeasurementStartsATentativeTrackThatIsDropped) {
  Tracker tracker(Config(0.0));
  std::vector<ArrivalPrediction> out;
  tracker.Frame(0.0, {{1, -0.05, 0.05, 0.005, false}}, &out);
  for (int k = 1; k <= 3; ++k) tracker.Frame(k * kPeriod, {}, &out);
  EXPECT_EQ(tracker.counters().started, 1);
  EXPECT_EQ(tracker.counters().confirmed, 0);
  EXPECT_EQ(tracker.counters().dropped, 1);
  EXPECT_EQ(tracker.counters().dropped_confirmed, 0);
  EXPECT_TRUE(out.empty());
}

TEST(Tracker, UnconfirmedTrackLeavesWithoutPrediction) {
  Tracker tracker(Config(0.0));
  std::vector<ArrivalPrediction> out;
  tracker.Frame(0.0, {{1, -0.002, 0.05, 0.005, false}}, &out);  // seen once, at the area's end
  tracker.Frame(kPeriod, {}, &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tracker.counters().left_unconfirmed, 1);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, CrossingPathsKeepTheirIdentities) {
  // A slow particle drifting up and a fast one drifting down: their y-order swaps in the
  // middle of the area, where they pass within 2.9 mm of each other (at frame 5).
  const SyntheticParticle slow = Straight(1, 0, {-0.101, 0.060}, {1.0, 0.25});
  const SyntheticParticle fast = Straight(2, 0, {-0.112, 0.075}, {1.5, -0.25});
  // Tolerance: 0.5 mm camera noise extrapolated over 30 mm of flight; a swap would miss by
  // the 25 mm the two particles are apart at x_A.
  const int exchanged = ExpectIdentitiesKept(slow, fast, 2e-3);
  // At 0.5 mm noise and 2.9 mm apart the noise itself can make the exchanged pairing the
  // likelier one for a frame (1 of these 100 draws); the tracks recover from it.
  EXPECT_LE(exchanged, 3);
}

TEST(Tracker, SideBySideParticlesThreeMillimetresApartStaySeparate) {
  const SyntheticParticle lower = Straight(1, 0, {-0.1005, 0.070}, {1.20, 0.00});
  const SyntheticParticle upper = Straight(2, 0, {-0.1010, 0.073}, {1.22, 0.01});
  // Tolerance: half the 3 mm between them, so a prediction at the wrong particle fails.
  const int exchanged = ExpectIdentitiesKept(lower, upper, 1.5e-3);
  EXPECT_LE(exchanged, 3);  // as above: 1 of these 100 draws
}

TEST(Tracker, SameInputSameOutput) {
  synthetic::StreamSpec spec;
  spec.particles = 60;
  spec.step_sigma = 0.005;
  const TrackerConfig c = Config(0.5e-3);
  const std::vector<SyntheticParticle> stream = synthetic::MakeStream(spec, c, 0.04);
  Tracker a(c), b(c);
  const DetectionNoise noise{0.5e-3, 0.1, 5};
  const std::vector<ArrivalPrediction> out_a = synthetic::RunTracker(stream, noise, &a);
  const std::vector<ArrivalPrediction> out_b = synthetic::RunTracker(stream, noise, &b);
  ASSERT_EQ(out_a.size(), out_b.size());
  ASSERT_FALSE(out_a.empty());
  for (size_t k = 0; k < out_a.size(); ++k) {
    EXPECT_EQ(out_a[k].particle, out_b[k].particle);
    EXPECT_EQ(out_a[k].track_id, out_b[k].track_id);
    EXPECT_EQ(out_a[k].arrival_time, out_b[k].arrival_time);  // bitwise
    EXPECT_EQ(out_a[k].y_at_arrival, out_b[k].y_at_arrival);
    EXPECT_EQ(out_a[k].reject, out_b[k].reject);
  }
}

}  // namespace
}  // namespace sorter::engine::sorting
