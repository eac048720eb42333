// The point-sphere path of DemWorld (a world whose shapes are all single spheres at their
// centre of mass: IntegratePoints, PointRow, FusedPlateContact, and with one shape the
// uniform path of dem_world_uniform.cc) against the general paths on the same scene: the
// fused clump kernel (FusedRow, taken when the model also has a clump shape, unused) and
// the sub-model calls (ContactLaw, taken with a rolling model the fused kernels do not
// cover, here one that gives no torque). All of them evaluate the one copy of the law
// (engine/dem/contact/linear_coulomb_law.h). The point path computes the geometry with
// other operations, so it agrees to round-off; the fused clump kernel writes the geometry
// as the sub-models do and agrees to the bit; the point path is bit-reproducible run to
// run, for one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"
#include "tests/engine/dem/world/box_plates.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;  // m
constexpr double kDensity = 2500.0;  // kg/m^3

using test_scenes::Box;

enum class Path { kPoint, kFusedClumpKernel, kSubModels };

struct Scene {
  bool two_sizes = false;    // two point shapes (radius 2.25 and 1.8 mm)
  double rolling = 0.0;      // mu_r of constant-torque rolling (0: rolling "none")
  int spheres_per_side = 6;  // a cube of side^3 spheres in the box
  int steps = 600;
  int threads = 1;
};

struct Result {
  std::vector<Eigen::Vector3d> position, velocity, rate;
  size_t contacts = 0;
};

Result RunScene(const Scene& s, Path path) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, kDensity, 0)};
  if (s.two_sizes) c.shapes.push_back(SingleSphere(0.8 * kRadius, kDensity, 0));
  if (path == Path::kFusedClumpKernel) {
    // A two-sphere clump the scene never uses: the world is no longer all point spheres.
    ClumpShape clump = SingleSphere(kRadius, kDensity, 0);
    clump.offsets = {Eigen::Vector3d(-0.5 * kRadius, 0, 0), Eigen::Vector3d(0.5 * kRadius, 0, 0)};
    clump.radii = {kRadius, kRadius};
    c.shapes.push_back(clump);
  }
  c.pairs.Set("P", "P", {0.5, 0.5, s.rolling});
  c.pairs.Set("P", "W", {0.5, 0.5, s.rolling});
  if (path == Path::kSubModels) {
    // Elastic-plastic rolling with mu_r = 0 gives a zero torque, and the fused kernels do
    // not cover it: every contact goes through the sub-model calls.
    EXPECT_EQ(s.rolling, 0.0);
    c.contact_models.rolling = "elastic_plastic";
  } else {
    c.contact_models.rolling = s.rolling > 0.0 ? "constant_torque" : "none";
  }
  const double pitch = 2.0 * kRadius * 1.02;
  c.walls.plates = Box(0.5 * s.spheres_per_side * pitch + 0.002);  // walls a gap from the cube's sides
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model, s.threads);
  // The kernel each path stands for, as the world chose it from the model.
  const StepKernel want = path == Path::kSubModels          ? StepKernel::kSubModels
                          : path == Path::kFusedClumpKernel ? StepKernel::kFusedClumps
                          : !s.two_sizes && s.rolling == 0.0 ? StepKernel::kUniform
                                                             : StepKernel::kPointSpheres;
  EXPECT_EQ(world.kernel(), want) << "the world took " << StepKernelName(world.kernel());
  const int n = s.spheres_per_side;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        // Neighbours approach each other (every sphere collides within a few steps), the
        // bottom layer starts just above the floor, and some spin: all terms of the law act.
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d v = 0.1 * sign * Eigen::Vector3d(1.0, 0.5, -0.25);
        const Eigen::Vector3d w = 20.0 * sign * Eigen::Vector3d(0.3, -1.0, 0.5);
        const Eigen::Vector3d p(-0.5 * n * pitch + (i + 0.5) * pitch, -0.5 * n * pitch + (j + 0.5) * pitch,
                                kRadius * 1.01 + k * pitch);
        const int shape = s.two_sizes && (i + 2 * j + k) % 3 == 0 ? 1 : 0;
        EXPECT_TRUE(world.AddClump(shape, p, v, Eigen::Quaterniond::Identity(), w).ok());
      }
    }
  }
  Result r;
  for (int step = 0; step < s.steps; ++step) {
    EXPECT_TRUE(world.Step().ok());
    r.contacts = std::max(r.contacts, world.contact_count());
  }
  r.position = world.state().position;
  r.velocity = world.state().velocity;
  r.rate = world.state().body_rate;
  return r;
}

void ExpectClose(const Result& a, const Result& b) {
  ASSERT_EQ(a.position.size(), b.position.size());
  double dx = 0.0, dv = 0.0, dw = 0.0;
  for (size_t k = 0; k < a.position.size(); ++k) {
    dx = std::max(dx, (a.position[k] - b.position[k]).norm());
    dv = std::max(dv, (a.velocity[k] - b.velocity[k]).norm());
    dw = std::max(dw, (a.rate[k] - b.rate[k]).norm());
  }
  // Round-off of different but equivalent operations, grown over the collisions: far below
  // anything physical (speeds ~0.1 m/s, spins ~20 rad/s).
  EXPECT_LT(dx, 1e-10) << "m";
  EXPECT_LT(dv, 1e-7) << "m/s";
  EXPECT_LT(dw, 1e-4) << "rad/s";
  EXPECT_GT(a.contacts, a.position.size() / 4) << "the scene must collide";
}

TEST(DemPointPath, OneSizeMatchesTheGeneralLaw) {
  const Scene s;
  const Result point = RunScene(s, Path::kPoint);
  ExpectClose(point, RunScene(s, Path::kSubModels));
  ExpectClose(point, RunScene(s, Path::kFusedClumpKernel));
}

TEST(DemPointPath, TwoSizesMatchTheGeneralLaw) {
  Scene s;
  s.two_sizes = true;
  const Result point = RunScene(s, Path::kPoint);
  ExpectClose(point, RunScene(s, Path::kSubModels));
  ExpectClose(point, RunScene(s, Path::kFusedClumpKernel));
}

TEST(DemPointPath, ConstantTorqueRollingMatchesTheClumpKernel) {
  Scene s;
  s.rolling = 0.02;
  ExpectClose(RunScene(s, Path::kPoint), RunScene(s, Path::kFusedClumpKernel));
}

void ExpectSameBits(const Result& a, const Result& b, const char* what) {
  ASSERT_EQ(a.position.size(), b.position.size());
  for (size_t k = 0; k < a.position.size(); ++k) {
    ASSERT_EQ(a.position[k], b.position[k]) << what << ", sphere " << k;
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << what << ", sphere " << k;
    ASSERT_EQ(a.rate[k], b.rate[k]) << what << ", sphere " << k;
  }
  EXPECT_GT(a.contacts, a.position.size() / 4) << "the scene must collide";
}

TEST(DemPointPath, TheFusedClumpKernelHasTheSubModelsBits) {
  // FusedRow and FusedPlateContact evaluate the law through the same code as the sub-models
  // (linear_coulomb_law.h) on geometry written with the same operations in the same
  // order: not close, the same bits, for one and two shape sizes.
  for (bool two_sizes : {false, true}) {
    Scene s;
    s.two_sizes = two_sizes;
    ExpectSameBits(RunScene(s, Path::kFusedClumpKernel), RunScene(s, Path::kSubModels),
                   two_sizes ? "two sizes" : "one size");
  }
}

TEST(DemPointPath, TwoThreadsMatchTheGeneralLaw) {
  // The uniform path's two-thread split (per-part buffers cut at each part's farthest
  // partner, each part kicking its own clumps) against the sub-model calls, also on two
  // threads: the same forces up to round-off, whatever the split.
  static_assert(16 * 16 * 16 >= 2 * DemWorld::kSpheresPerThread);
  Scene s;
  s.spheres_per_side = 16;
  s.steps = 150;
  s.threads = 2;
  ExpectClose(RunScene(s, Path::kPoint), RunScene(s, Path::kSubModels));
}

TEST(DemPointPath, SameBitsEveryRunOnOneAndTwoThreads) {
  // 16^3 = 4096 spheres: above 2 kSpheresPerThread, so two threads really split the work.
  static_assert(16 * 16 * 16 >= 2 * DemWorld::kSpheresPerThread);
  for (int threads : {1, 2}) {
    Scene s;
    s.spheres_per_side = 16;
    s.steps = 150;
    s.threads = threads;
    ExpectSameBits(RunScene(s, Path::kPoint), RunScene(s, Path::kPoint), threads == 1 ? "one thread" : "two threads");
  }
}

}  // namespace
}  // namespace sorter::engine::dem
