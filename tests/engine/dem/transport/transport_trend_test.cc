// Seed Fig. 8's trends on a short run: particles move with a slow belt and slip on a fast
// one, their velocity spreads when they slip, and a faster belt spreads the same mass flow
// thinner. The run is short (1.3 s, 20 steps per contact, a low mass flow) so the
// tolerances are trends with margins, not levels; the full table is the transport job's.
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/dem/transport/transport_study.h"

namespace sorter::engine::dem {
namespace {

TransportStudyConfig ShortStudy(std::vector<double> belt_velocities, double mass_flow) {
  TransportStudyConfig c;
  c.belt_velocities = std::move(belt_velocities);
  c.mass_flows = {mass_flow};
  TransportMaterial brick;
  brick.name = "brick";
  brick.pair_code = "B";
  EXPECT_EQ(LoadBuiltinClumpLibrary("brick", &brick.library), "");
  brick.mass_fraction = 1.0;
  c.materials = {brick};
  c.dem.time_step = 2.5e-5;  // 20 steps per contact: the engine's minimum, to keep the test short
  c.duration = 1.3;
  c.warmup = 0.8;
  c.threads = 1;  // a few hundred clumps: one thread is faster than two (fork/join per stage)
  c.seed = 7;
  return c;
}

const TransportEdgeStats& Edge(const TransportStudyResult& r, double v) {
  for (const auto& e : r.edge) {
    if (e.belt_velocity == v) return e;
  }
  ADD_FAILURE() << "no edge row at " << v;
  return r.edge.front();
}

TEST(TransportTrend, SlowBeltCarriesFastBeltSlipsAndThinsTheFeed) {
  const TransportStudyConfig c = ShortStudy({1.1, 2.9}, 0.05);
  TransportStudyResult r;
  const EngineError e = RunTransportStudy(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  for (const auto& p : r.points) {
    std::printf("v_belt %.2f: occupancy %.4f, inserted %lld, crossed %lld, lost %lld, deferred %lld, peak %lld, %.3g "
                "sphere-steps/s, %.1f s\n",
                p.belt_velocity, p.occupancy, p.inserted, p.crossed, p.lost, p.inlet_deferred, p.peak_clumps,
                p.sphere_steps_per_second, p.wall_time_seconds);
  }
  for (const auto& x : r.edge) {
    std::printf("v_belt %.2f %s: n %lld, mean %.3f, std %.3f, p05 %.3f, p95 %.3f, flow %.4f kg/s\n", x.belt_velocity,
                x.material.c_str(), x.count, x.mean_velocity, x.velocity_std, x.velocity_p05, x.velocity_p95,
                x.mass_flow_at_edge);
  }
  const TransportEdgeStats& slow = Edge(r, 1.1);
  const TransportEdgeStats& fast = Edge(r, 2.9);
  ASSERT_GT(slow.count, 20);
  ASSERT_GT(fast.count, 20);
  // Slow belt: the particles have time to reach belt speed (within 10 %).
  EXPECT_NEAR(slow.mean_velocity, 1.1, 0.11);
  // Fast belt: clear slip (seed: ~2.4 of 2.9 m/s), but still faster than on the slow belt.
  EXPECT_LT(fast.mean_velocity, 0.92 * 2.9);
  EXPECT_GT(fast.mean_velocity, slow.mean_velocity);
  // Slip spreads the velocities.
  EXPECT_GT(fast.velocity_std, slow.velocity_std);
  // The same mass flow covers less of a faster belt.
  EXPECT_LT(r.points[1].occupancy, r.points[0].occupancy);
}

}  // namespace
}  // namespace sorter::engine::dem
