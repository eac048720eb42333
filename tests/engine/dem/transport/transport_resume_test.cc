// Checkpoint and resume of the transport study (docs/checkpoints.md): a study stopped at
// any step and continued from its checkpoint in a fresh run gives exactly the result of
// the uninterrupted study (every row, bit for bit; only wall times differ), and the
// checkpoint the resumed study hands out at the next step is byte for byte the one the
// uninterrupted study hands out there. The second part is what catches state that is not
// saved: a missing piece changes the bytes long before it changes a mean.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/dem/transport/transport_study.h"

namespace sorter::engine::dem {
namespace {

// Two velocities x one flow, short: the belt still fills and clumps cross the edge.
TransportStudyConfig SmallStudy(int threads) {
  TransportStudyConfig c;
  c.belt_velocities = {1.1, 2.1};
  c.mass_flows = {0.05};
  TransportMaterial brick;
  brick.name = "brick";
  brick.pair_code = "B";
  EXPECT_EQ(LoadBuiltinClumpLibrary("brick", &brick.library), "");
  TransportMaterial sand = brick;
  sand.name = "sand_lime_brick";
  sand.pair_code = "SB";
  EXPECT_EQ(LoadBuiltinClumpLibrary("sand_lime_brick", &sand.library), "");
  brick.mass_fraction = 0.6;
  sand.mass_fraction = 0.4;
  c.materials = {brick, sand};
  c.dem.time_step = 2.5e-5;
  c.duration = 0.9;
  c.warmup = 0.6;
  c.sample_interval = 0.02;
  c.threads = threads;
  c.seed = 11;
  return c;
}

// Hands out a checkpoint when asked the n-th time (1-based), and every one after it when
// `keep_all`; records them with their call numbers.
class CheckpointAt : public RunObserver {
 public:
  explicit CheckpointAt(long long n) : n_(n) {}
  bool ShouldCheckpoint() override { return ++asked_ >= n_ && asked_ <= n_ + 1; }
  void OnCheckpoint(const std::string& state, double /*simulated_time*/) override { states.push_back(state); }
  std::vector<std::string> states;

 private:
  long long n_, asked_ = 0;
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameStudy(const TransportStudyResult& a, const TransportStudyResult& b) {
  ASSERT_EQ(a.edge.size(), b.edge.size());
  for (size_t i = 0; i < a.edge.size(); ++i) {
    const TransportEdgeStats &x = a.edge[i], &y = b.edge[i];
    EXPECT_EQ(x.material, y.material);
    EXPECT_EQ(x.count, y.count) << i;
    for (auto [p, q] : {std::pair{x.mean_velocity, y.mean_velocity}, {x.velocity_std, y.velocity_std},
                        {x.velocity_p05, y.velocity_p05}, {x.velocity_p95, y.velocity_p95},
                        {x.mass_flow_at_edge, y.mass_flow_at_edge}, {x.occupancy, y.occupancy},
                        {x.mean_lateral_velocity, y.mean_lateral_velocity}, {x.slip, y.slip}}) {
      EXPECT_TRUE(SameBits(p, q)) << "edge row " << i << ": " << p << " vs " << q;
    }
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    const TransportPointSummary &x = a.points[i], &y = b.points[i];
    EXPECT_TRUE(SameBits(x.occupancy, y.occupancy)) << i;
    EXPECT_TRUE(SameBits(x.occupancy_std, y.occupancy_std)) << i;
    EXPECT_EQ(x.inserted, y.inserted) << i;
    EXPECT_EQ(x.crossed, y.crossed) << i;
    EXPECT_EQ(x.lost, y.lost) << i;
    EXPECT_EQ(x.inlet_deferred, y.inlet_deferred) << i;
    EXPECT_EQ(x.peak_clumps, y.peak_clumps) << i;
    EXPECT_EQ(x.steps, y.steps) << i;
    EXPECT_EQ(x.sphere_steps, y.sphere_steps) << i;
  }
  ASSERT_EQ(a.histogram.size(), b.histogram.size());
  for (size_t i = 0; i < a.histogram.size(); ++i) EXPECT_EQ(a.histogram[i].count, b.histogram[i].count) << i;
  ASSERT_EQ(a.time_series.size(), b.time_series.size());
  for (size_t i = 0; i < a.time_series.size(); ++i) {
    const TransportTimeSample &x = a.time_series[i], &y = b.time_series[i];
    EXPECT_EQ(x.crossings, y.crossings) << i;
    EXPECT_EQ(x.clumps_in_scene, y.clumps_in_scene) << i;
    EXPECT_TRUE(SameBits(x.occupancy, y.occupancy)) << i;
    EXPECT_TRUE(SameBits(x.time, y.time)) << i;
    EXPECT_TRUE(std::isnan(x.mean_velocity) ? std::isnan(y.mean_velocity) : SameBits(x.mean_velocity, y.mean_velocity))
        << i;
  }
}

class TransportResume : public ::testing::TestWithParam<int> {};

TEST_P(TransportResume, AStudyResumedAtAnyStepEqualsTheUninterruptedOne) {
  const int threads = GetParam();
  const TransportStudyConfig c = SmallStudy(threads);
  TransportStudyResult plain;
  ASSERT_TRUE(RunTransportStudy(c, NullObserver(), &plain).ok());
  ASSERT_EQ(plain.points.size(), 2u);
  ASSERT_GT(plain.points[0].crossed + plain.points[1].crossed, 0) << "nothing crossed: the test would prove little";
  const long long steps = plain.points[0].steps;  // per point
  // Checkpoint calls are asked after every step but a point's last: steps - 1 per point.
  // In point 0 after its warm-up (clumps on the belt, crossings counted), and in point 1
  // (the finished point's rows come from the state).
  for (long long n : {(steps * 8) / 10, steps + steps / 3}) {
    SCOPED_TRACE("checkpoint at call " + std::to_string(n));
    CheckpointAt first(n);
    TransportStudyResult interrupted;
    ASSERT_TRUE(RunTransportStudy(c, first, &interrupted).ok());
    ASSERT_EQ(first.states.size(), 2u) << "a state at call n and at n + 1";
    ExpectSameStudy(plain, interrupted);  // checkpointing only reads

    TransportStateInfo info;
    ASSERT_TRUE(InspectTransportState(first.states[0], &info).ok());
    EXPECT_EQ(info.threads, threads);
    EXPECT_EQ(info.point_count, 2);

    CheckpointAt again(1);
    TransportStudyResult resumed;
    bool refused = true;
    const EngineError e = ResumeTransportStudy(c, first.states[0], again, &resumed, &refused);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_FALSE(refused);
    ExpectSameStudy(plain, resumed);
    ASSERT_FALSE(again.states.empty());
    EXPECT_TRUE(again.states[0] == first.states[1]) << "the resumed study's next checkpoint differs in its bytes";
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, TransportResume, ::testing::Values(1, 2));

TEST(TransportResumeRefusal, AStateOfAnotherConfigOrDamagedIsRefusedBeforeAnythingRuns) {
  TransportStudyConfig c = SmallStudy(1);
  c.duration = 0.2;  // a state is all this needs
  c.warmup = 0.1;
  CheckpointAt at(10);
  TransportStudyResult r;
  ASSERT_TRUE(RunTransportStudy(c, at, &r).ok());
  ASSERT_FALSE(at.states.empty());

  TransportStudyConfig other = c;
  other.seed = 12;
  bool refused = false;
  EngineError e = ResumeTransportStudy(other, at.states[0], NullObserver(), &r, &refused);
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(refused);
  EXPECT_NE(e.message.find("another configuration"), std::string::npos) << e.message;
  // Another material pair table (the DEM settings are part of the fingerprint).
  TransportStudyConfig other_pairs = c;
  const MaterialPairEntry first = other_pairs.dem.pairs.entries().at(0);
  other_pairs.dem.pairs.Set(first.a, first.b, {first.values.restitution + 0.05, first.values.sliding_friction,
                                               first.values.rolling_friction});
  refused = false;
  e = ResumeTransportStudy(other_pairs, at.states[0], NullObserver(), &r, &refused);
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(refused);
  EXPECT_NE(e.message.find("another configuration"), std::string::npos) << e.message;

  std::string damaged = at.states[0];
  damaged[damaged.size() / 2] ^= 0x5a;
  refused = false;
  e = ResumeTransportStudy(c, damaged, NullObserver(), &r, &refused);
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(refused);
  EXPECT_EQ(e.message.rfind("state: ", 0), 0u) << e.message;
}

}  // namespace
}  // namespace sorter::engine::dem
