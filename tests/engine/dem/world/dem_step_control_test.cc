// The control stage of DemWorld::Step (dem_world.h, StepControl) and the Verlet skin's
// neutrality. A control is called once per step after the remove stage with the step's
// start and end times and the state at the end, may remove clumps, and its error stops the
// step; the stage is timed and the profile keeps the peak counts. The skin only decides
// which candidate pairs the list holds, never which contacts carry force, so on one thread
// a run of colliding clumps is bit-identical for any skin (the default changed from 0.5 to
// 2 mm for speed: this is what makes that free of model change).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "engine/dem/world/dem_world.h"
#include "tests/engine/dem/world/box_plates.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;  // m
constexpr double kDensity = 2500.0;  // kg/m^3

DemModel ClumpModel(double skin, int side) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  ClumpShape clump = SingleSphere(kRadius, kDensity, 0);
  clump.offsets = {Eigen::Vector3d(-0.4 * kRadius, 0, 0), Eigen::Vector3d(0.4 * kRadius, 0, 0)};
  clump.radii = {0.6 * kRadius, 0.6 * kRadius};
  clump.principal_moments = Eigen::Vector3d(1.0, 1.3, 1.3) * clump.principal_moments.x();
  c.shapes = {SingleSphere(kRadius, kDensity, 0), clump};
  c.pairs.Set("P", "P", {0.5, 0.5, 0.1});
  c.pairs.Set("P", "W", {0.5, 0.5, 0.1});
  c.contact_models.rolling = "constant_torque";
  c.skin = skin;
  c.walls.plates = test_scenes::Box(0.5 * side * 2.0 * kRadius * 1.02 + 0.002);
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  return model;
}

void Fill(int side, DemWorld* world) {
  const double pitch = 2.0 * kRadius * 1.02;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d v = 0.3 * sign * Eigen::Vector3d(1.0, 0.5, -0.25);
        const Eigen::Vector3d w = 20.0 * sign * Eigen::Vector3d(0.3, -1.0, 0.5);
        const Eigen::Vector3d p(-0.5 * side * pitch + (i + 0.5) * pitch, -0.5 * side * pitch + (j + 0.5) * pitch,
                                kRadius * 1.01 + k * pitch);
        ASSERT_TRUE(world
                        ->AddClump((i + j + k) % 2, p, v, Eigen::Quaterniond(1, 0.1 * i, 0.2 * j, 0.1 * k).normalized(),
                                   w)
                        .ok());
      }
    }
  }
}

// Records every call, and removes one clump at a chosen step.
class RecordingControl final : public StepControl {
 public:
  EngineError Control(double t_prev, double t, DemWorld* world) override {
    calls.push_back({t_prev, t, world->state().time, world->state().step});
    if (world->state().step == remove_at) removed = world->RemoveClumps({remove_id});
    if (world->state().step == fail_at) return EngineError::Numerical("control failed on purpose");
    return EngineError::Ok();
  }
  struct Call {
    double t_prev, t, state_time;
    long long state_step;
  };
  std::vector<Call> calls;
  long long remove_at = -1, fail_at = -1;
  uint32_t remove_id = 0;
  size_t removed = 0;
};

TEST(DemStepControl, CalledOncePerStepAtTheStepsEndAndMayRemoveClumps) {
  const DemModel model = ClumpModel(2e-3, 4);
  DemWorld world(model, 1);
  ASSERT_NO_FATAL_FAILURE(Fill(4, &world));
  RecordingControl control;
  control.remove_at = 5;
  control.remove_id = world.state().id[3];
  world.AddControl(&control);
  const double dt = model.config().time_step;
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(world.Step().ok());
  ASSERT_EQ(control.calls.size(), 10u);
  for (size_t k = 0; k < control.calls.size(); ++k) {
    const RecordingControl::Call& c = control.calls[k];
    EXPECT_EQ(c.state_step, static_cast<long long>(k + 1));  // after the clock's advance
    EXPECT_DOUBLE_EQ(c.t, c.state_time);
    EXPECT_NEAR(c.t - c.t_prev, dt, 1e-15);
    if (k > 0) {
      EXPECT_EQ(c.t_prev, control.calls[k - 1].t);
    }
  }
  EXPECT_EQ(control.removed, 1u);
  EXPECT_EQ(world.state().size(), 63u);
  EXPECT_GT(world.profile().seconds[static_cast<size_t>(Stage::kControl)], 0.0);
  EXPECT_EQ(world.profile().peak_clumps, 64);
  EXPECT_EQ(world.profile().peak_spheres, 32 + 2 * 32);
  EXPECT_STREQ(StageName(Stage::kControl), "control");
}

TEST(DemStepControl, AnErrorStopsTheStepWithItsMessage) {
  const DemModel model = ClumpModel(2e-3, 3);
  DemWorld world(model, 1);
  ASSERT_NO_FATAL_FAILURE(Fill(3, &world));
  RecordingControl control;
  control.fail_at = 3;
  world.AddControl(&control);
  ASSERT_TRUE(world.Step().ok());
  ASSERT_TRUE(world.Step().ok());
  const EngineError e = world.Step();
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.message.find("control failed on purpose"), std::string::npos) << e.message;
}

bool SameBits(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
}

TEST(DemSkin, OneThreadRunIsBitIdenticalForAnySkin) {
  // 6^3 = 216 clumps bouncing in a box for 3000 steps: many contacts begin and end, the
  // list is rebuilt dozens of times at 0.5 mm and a few times at 3 mm.
  std::vector<DemState> finals;
  std::vector<long long> rebuilds;
  for (double skin : {0.5e-3, 2e-3, 3e-3}) {
    const DemModel model = ClumpModel(skin, 6);
    DemWorld world(model, 1);
    ASSERT_NO_FATAL_FAILURE(Fill(6, &world));
    for (int k = 0; k < 3000; ++k) ASSERT_TRUE(world.Step().ok());
    finals.push_back(world.state());
    rebuilds.push_back(world.neighbour_rebuilds());
  }
  EXPECT_GT(rebuilds[0], 2 * rebuilds[1]) << "the skin should change how often the list is built";
  for (size_t k = 1; k < finals.size(); ++k) {
    EXPECT_TRUE(SameBits(finals[0].position, finals[k].position)) << "skin case " << k;
    EXPECT_TRUE(SameBits(finals[0].velocity, finals[k].velocity)) << "skin case " << k;
    EXPECT_TRUE(SameBits(finals[0].body_rate, finals[k].body_rate)) << "skin case " << k;
  }
}

}  // namespace
}  // namespace sorter::engine::dem
