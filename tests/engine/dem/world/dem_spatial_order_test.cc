// DemWorld::SortClumpsSpatially (dem_world_order.cc): a closed scene of single spheres
// added layer by layer (the order of a pour) is reordered by cell at a list build. The
// physics must not notice: against the same scene kept in its order (a source that adds
// nothing holds the world to it), every clump, found by its id, ends where it would have,
// up to the round-off of a different summation order. The sort comes after 60 steps, while
// neighbours along x and the floor are in contact: their springs must be carried through
// it, and those along x, whose spheres swap order, with their sign turned.
// And a run checkpointed before or after the sort resumes bit for bit.
//
// Also the other closed-scene shortcut of the uniform path: the next step's first half
// kick and drift done ahead by the kick (DemWorld::ahead_*) give the bits of the drift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"
#include "tests/engine/dem/world/box_plates.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;  // m
constexpr double kDensity = 2500.0;  // kg/m^3
constexpr double kPitch = 2.0 * kRadius * 1.02;

// Adds nothing; while registered, the world keeps its clumps in the order they came.
class HoldSource : public ClumpSource {
 public:
  void Emit(const DemState&, std::vector<NewClump>*) override {}
};

using test_scenes::Box;

DemModel Model(int side) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, kDensity, 0)};
  c.pairs.Set("P", "P", {0.5, 0.5, 0.0});
  c.pairs.Set("P", "W", {0.5, 0.5, 0.0});
  c.walls.plates = Box(0.5 * side * kPitch + 0.002);
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  return model;
}

// A flat bed of side x side x layers, layer by layer (z slowest): the reverse of the cell
// order, whose slowest axis is a horizontal one (the bed's longest extent). Each row runs
// towards -x, so the sort turns every pair along x around (its spring changes sign).
void Pour(int side, int layers, DemWorld* world) {
  for (int k = 0; k < layers; ++k) {
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d v = 0.1 * sign * Eigen::Vector3d(1.0, 0.5, -0.25);
        const Eigen::Vector3d w = 20.0 * sign * Eigen::Vector3d(0.3, -1.0, 0.5);
        const Eigen::Vector3d p(0.5 * side * kPitch - (i + 0.5) * kPitch, -0.5 * side * kPitch + (j + 0.5) * kPitch,
                                kRadius * 1.002 + k * kPitch);
        ASSERT_TRUE(world->AddClump(0, p, v, Eigen::Quaterniond::Identity(), w).ok());
      }
    }
  }
}

bool IdsIncrease(const DemState& s) {
  for (size_t c = 1; c < s.size(); ++c) {
    if (!(s.id[c - 1] < s.id[c])) return false;
  }
  return true;
}

std::string Save(const DemWorld& world) {
  StateWriter w("dem-order-test");
  world.SaveState(&w);
  return w.Finish();
}

bool SameBits(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}

TEST(DemSpatialOrder, SortedRunMatchesTheRunInPourOrder) {
  constexpr int kSide = 32, kLayers = 4;  // 4096 spheres: two step threads split the work
  static_assert(kSide * kSide * kLayers >= 2 * DemWorld::kSpheresPerThread);
  const DemModel model = Model(kSide);
  HoldSource hold_sorted, hold_kept;
  DemWorld sorted(model, 2), kept(model, 2);
  ASSERT_NO_FATAL_FAILURE(Pour(kSide, kLayers, &sorted));
  ASSERT_NO_FATAL_FAILURE(Pour(kSide, kLayers, &kept));
  sorted.AddSource(&hold_sorted);
  kept.AddSource(&hold_kept);
  for (int s = 0; s < 60; ++s) {
    const EngineError e = sorted.Step(), f = kept.Step();
    ASSERT_TRUE(e.ok() && f.ok()) << e.message << f.message;
  }
  ASSERT_TRUE(IdsIncrease(sorted.state()));
  ASSERT_GT(sorted.contact_count(), 1000u) << "springs must have formed before the sort";
  sorted.RemoveSource(&hold_sorted);  // the next step's list build sorts
  for (int s = 0; s < 60; ++s) {
    const EngineError e = sorted.Step(), f = kept.Step();
    ASSERT_TRUE(e.ok() && f.ok()) << e.message << f.message;
  }

  const DemState& a = sorted.state();
  const DemState& b = kept.state();
  EXPECT_FALSE(IdsIncrease(a)) << "the clumps were not reordered";
  EXPECT_TRUE(IdsIncrease(b));
  ASSERT_EQ(a.size(), b.size());
  std::unordered_map<uint32_t, size_t> in_b;
  for (size_t c = 0; c < b.size(); ++c) in_b[b.id[c]] = c;
  double dx = 0.0, dv = 0.0, dw = 0.0;
  for (size_t c = 0; c < a.size(); ++c) {
    const size_t d = in_b.at(a.id[c]);
    dx = std::max(dx, (a.position[c] - b.position[d]).norm());
    dv = std::max(dv, (a.velocity[c] - b.velocity[d]).norm());
    dw = std::max(dw, (a.body_rate[c] - b.body_rate[d]).norm());
  }
  // Round-off of another summation order, grown over 60 steps of collisions: far below
  // anything physical (speeds ~0.1 m/s, spins ~20 rad/s). Measured: pair springs kept with
  // the wrong sign move spheres by 1.2e-5 m in these steps, wall springs left under their
  // old keys by 2.4e-9 m, all history lost by 1.5e-6 m.
  EXPECT_LT(dx, 1e-10) << "m";
  EXPECT_LT(dv, 1e-7) << "m/s";
  EXPECT_LT(dw, 1e-4) << "rad/s";
  EXPECT_EQ(sorted.contact_count(), kept.contact_count());
}

TEST(DemSpatialOrder, CheckpointsBeforeAndAfterTheSortResumeBitForBit) {
  constexpr int kSide = 20, kLayers = 4;  // 1600 spheres: above the sort's minimum
  const DemModel model = Model(kSide);
  HoldSource hold;
  DemWorld original(model, 1);
  ASSERT_NO_FATAL_FAILURE(Pour(kSide, kLayers, &original));
  original.AddSource(&hold);
  std::string before, after;
  for (int s = 1; s <= 300; ++s) {
    ASSERT_TRUE(original.Step().ok());
    if (s == 100) {
      original.RemoveSource(&hold);
      before = Save(original);  // the list is invalid: the resumed world sorts at its next step
    }
    if (s == 200) after = Save(original);
  }
  ASSERT_FALSE(IdsIncrease(original.state())) << "the clumps were not reordered";
  for (const auto& [saved, at] : {std::pair{before, 100}, std::pair{after, 200}}) {
    DemWorld resumed(model, 1);
    StateReader r;
    ASSERT_TRUE(StateReader::Open(saved, "dem-order-test", &r).ok());
    const EngineError e = resumed.LoadState(&r);
    ASSERT_TRUE(e.ok()) << e.message;
    ASSERT_TRUE(r.Finish().ok());
    for (int s = at + 1; s <= 300; ++s) ASSERT_TRUE(resumed.Step().ok());
    EXPECT_EQ(original.state().id, resumed.state().id) << "saved at step " << at;
    EXPECT_TRUE(SameBits(original.state().position, resumed.state().position)) << "saved at step " << at;
    EXPECT_TRUE(SameBits(original.state().velocity, resumed.state().velocity)) << "saved at step " << at;
    EXPECT_TRUE(Save(original) == Save(resumed)) << "saved at step " << at;
  }
}

// In cell order already (x slowest, z fastest): nothing to sort, so the two worlds below
// keep one order and can be compared bit for bit.
void Stack(int side, int layers, DemWorld* world) {
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < layers; ++k) {
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d p(-0.5 * side * kPitch + (i + 0.5) * kPitch, -0.5 * side * kPitch + (j + 0.5) * kPitch,
                                kRadius * 1.002 + k * kPitch);
        ASSERT_TRUE(world->AddClump(0, p, 0.1 * sign * Eigen::Vector3d(1.0, 0.5, -0.25), Eigen::Quaterniond::Identity(),
                                    20.0 * sign * Eigen::Vector3d(0.3, -1.0, 0.5))
                        .ok());
      }
    }
  }
}

void ExpectDriftAheadGivesTheDriftsBits(int side, int threads) {
  const DemModel model = Model(side);
  HoldSource hold;  // a source: the kick may not drift ahead (the insert stage comes between)
  DemWorld ahead(model, threads), plain(model, threads);
  ASSERT_NO_FATAL_FAILURE(Stack(side, 4, &ahead));
  ASSERT_NO_FATAL_FAILURE(Stack(side, 4, &plain));
  plain.AddSource(&hold);
  for (int s = 0; s < 300; ++s) {
    const EngineError e = ahead.Step(), f = plain.Step();
    ASSERT_TRUE(e.ok() && f.ok()) << e.message << f.message;
  }
  ASSERT_GT(ahead.contact_count(), 0u) << "the bed must collide";
  ASSERT_TRUE(IdsIncrease(ahead.state())) << "sorted: the comparison below needs one order";
  EXPECT_TRUE(SameBits(ahead.state().position, plain.state().position));
  EXPECT_TRUE(SameBits(ahead.state().velocity, plain.state().velocity));
  EXPECT_TRUE(SameBits(ahead.state().body_rate, plain.state().body_rate));
  EXPECT_TRUE(SameBits(ahead.state().force, plain.state().force));
}

TEST(DemDriftAhead, OneThreadGivesTheDriftsBits) { ExpectDriftAheadGivesTheDriftsBits(12, 1); }
TEST(DemDriftAhead, TwoThreadsGiveTheDriftsBits) {
  static_assert(32 * 32 * 4 >= 2 * DemWorld::kSpheresPerThread);
  ExpectDriftAheadGivesTheDriftsBits(32, 2);
}

}  // namespace
}  // namespace sorter::engine::dem
