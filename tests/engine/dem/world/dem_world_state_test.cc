// DemWorld::SaveState / LoadState (dem_world_state.cc, docs/checkpoints.md): a bed of
// colliding spheres in a box, saved after k steps and loaded into a fresh world, continues
// bit for bit: the final state and the state saved again at the end are identical to the
// uninterrupted world's. On every kernel path (point spheres, multi-sphere clumps with the
// fused kernel, the sub-model calls with rolling history) and with two step threads.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"
#include "tests/engine/dem/world/box_plates.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;  // m
constexpr double kDensity = 2500.0;  // kg/m^3

enum class Path { kPoint, kClumps, kSubModels };

using test_scenes::Box;

DemModel Model(Path path, int side) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, kDensity, 0)};
  if (path == Path::kClumps) {
    ClumpShape clump = SingleSphere(kRadius, kDensity, 0);
    clump.offsets = {Eigen::Vector3d(-0.4 * kRadius, 0, 0), Eigen::Vector3d(0.4 * kRadius, 0, 0)};
    clump.radii = {0.6 * kRadius, 0.6 * kRadius};
    clump.principal_moments = Eigen::Vector3d(1.0, 1.3, 1.3) * clump.principal_moments.x();
    c.shapes.push_back(clump);
  }
  const double mu_r = path == Path::kClumps ? 0.1 : 0.0;
  c.pairs.Set("P", "P", {0.5, 0.5, mu_r});
  c.pairs.Set("P", "W", {0.5, 0.5, mu_r});
  c.contact_models.rolling = path == Path::kSubModels ? "elastic_plastic" : (mu_r > 0 ? "constant_torque" : "none");
  const double pitch = 2.0 * kRadius * 1.02;
  c.walls.plates = Box(0.5 * side * pitch + 0.002);
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  return model;
}

void Fill(Path path, int side, DemWorld* world) {
  const double pitch = 2.0 * kRadius * 1.02;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d v = 0.1 * sign * Eigen::Vector3d(1.0, 0.5, -0.25);
        const Eigen::Vector3d w = 20.0 * sign * Eigen::Vector3d(0.3, -1.0, 0.5);
        const Eigen::Vector3d p(-0.5 * side * pitch + (i + 0.5) * pitch, -0.5 * side * pitch + (j + 0.5) * pitch,
                                kRadius * 1.01 + k * pitch);
        const int shape = path == Path::kClumps && (i + j + k) % 3 == 0 ? 1 : 0;
        ASSERT_TRUE(world->AddClump(shape, p, v, Eigen::Quaterniond(1, 0.1 * i, 0.2 * j, 0.1 * k).normalized(), w).ok());
      }
    }
  }
}

std::string Save(const DemWorld& world) {
  StateWriter w("dem-world-test");
  world.SaveState(&w);
  return w.Finish();
}

bool SameBits(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}

void CheckRoundTrip(Path path, int side, int threads, int save_at, int steps) {
  const DemModel model = Model(path, side);
  DemWorld original(model, threads);
  ASSERT_NO_FATAL_FAILURE(Fill(path, side, &original));
  std::string at_k;
  for (int s = 1; s <= steps; ++s) {
    ASSERT_TRUE(original.Step().ok());
    if (s == save_at) at_k = Save(original);
  }
  ASSERT_GT(original.contact_count(), 0u) << "the bed must collide";

  DemWorld resumed(model, threads);
  StateReader r;
  ASSERT_TRUE(StateReader::Open(at_k, "dem-world-test", &r).ok());
  const EngineError e = resumed.LoadState(&r);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_TRUE(r.Finish().ok());
  for (int s = save_at + 1; s <= steps; ++s) ASSERT_TRUE(resumed.Step().ok());

  EXPECT_TRUE(SameBits(original.state().position, resumed.state().position));
  EXPECT_TRUE(SameBits(original.state().velocity, resumed.state().velocity));
  EXPECT_TRUE(SameBits(original.state().body_rate, resumed.state().body_rate));
  EXPECT_TRUE(SameBits(original.state().force, resumed.state().force));
  EXPECT_EQ(original.profile().steps, resumed.profile().steps);
  EXPECT_EQ(original.profile().contacts, resumed.profile().contacts);
  EXPECT_TRUE(Save(original) == Save(resumed)) << "the state saved at the end differs";
}

TEST(DemWorldState, PointSpheres) { CheckRoundTrip(Path::kPoint, 6, 1, 150, 500); }
TEST(DemWorldState, ClumpsWithRollingTorque) { CheckRoundTrip(Path::kClumps, 6, 1, 211, 500); }
TEST(DemWorldState, SubModelsWithRollingHistory) { CheckRoundTrip(Path::kSubModels, 6, 1, 97, 400); }
// Above 2 kSpheresPerThread spheres the step runs on two threads: the work split and the
// summation order must come back too.
TEST(DemWorldState, TwoStepThreads) { CheckRoundTrip(Path::kPoint, 17, 2, 60, 160); }

TEST(DemWorldState, AStateOfAnotherModelIsRefused) {
  const DemModel a = Model(Path::kPoint, 4), b = Model(Path::kClumps, 4);
  DemWorld world(a, 1);
  ASSERT_NO_FATAL_FAILURE(Fill(Path::kPoint, 4, &world));
  ASSERT_TRUE(world.Step().ok());
  const std::string bytes = Save(world);
  DemWorld other(b, 1);
  StateReader r;
  ASSERT_TRUE(StateReader::Open(bytes, "dem-world-test", &r).ok());
  EXPECT_FALSE(other.LoadState(&r).ok());
  DemWorld more_threads(a, 2);
  ASSERT_TRUE(StateReader::Open(bytes, "dem-world-test", &r).ok());
  EXPECT_FALSE(more_threads.LoadState(&r).ok());
}

}  // namespace
}  // namespace sorter::engine::dem
