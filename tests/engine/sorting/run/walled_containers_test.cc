// The walled container model in the DEM (container_walls.h, container_capture.h): the
// six plates land where the 2D boxes are, and single particles thrown at the containers
// get the fates the two models promise: into the reject opening = reject in both, at the
// reject box's lower wall from outside = lost on contact with capture planes but a
// rebound with walls (a later fate, never reject), down into the accept box = accept in
// both (half a box deeper, so later, with walls).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/sorting/run/container_walls.h"
#include "engine/sorting/run/sorting_run.h"
#include "engine/sorting/run/sorting_setup.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kY = 0.0725;  // m, mid-belt
const double kAlpha = 60.4 * std::numbers::pi / 180.0;
const Eigen::Vector2d kAlong(-std::cos(kAlpha), std::sin(kAlpha));
const Eigen::Vector2d kInward(std::sin(kAlpha), std::cos(kAlpha));
const Eigen::Vector2d kP0(0.12, -0.02);

// No reject material (nothing fires, no jets), the default containers at an explicit
// arrangement (reject pivot 0.12 m, accept opening at 0.25 m), explicit particles only.
SortingRunConfig BareConfig(ContainerModel containers) {
  SortingRunConfig c = testing::TestSortingConfig(1.1);
  c.materials[1].reject = false;
  c.arrangement_source = ArrangementSource::kExplicit;
  c.mass_flow = 0.0;
  c.warmup = 0.0;
  c.duration = 0.4;
  c.model = SortingModelKind::kLineScan;
  c.detection.mean_particle_velocity = 1.1;
  c.recheck_sample = 0;
  c.containers = containers;
  return c;
}

struct Outcome {
  std::string fate;
  double time = 0.0;
};

Outcome Throw(ContainerModel containers, const Eigen::Vector2d& xz, const Eigen::Vector2d& v_xz) {
  SortingRunConfig c = BareConfig(containers);
  SortingParticle p;
  p.material = 1;
  p.template_index = 0;
  p.position = Eigen::Vector3d(xz.x(), kY, xz.y());
  p.velocity = Eigen::Vector3d(v_xz.x(), 0.0, v_xz.y());
  c.particles = {p};
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  if (r.fates.size() != 1) return {"no fate", 0.0};
  return {r.fates[0].fate, r.fates[0].time};
}

TEST(WalledContainers, SixPlatesWhereTheBoxesAre) {
  SortingRunConfig capture = BareConfig(ContainerModel::kCapturePlanes);
  SortingRunConfig walled = BareConfig(ContainerModel::kWalled);
  const SortingShapes shapes = BuildSortingShapes(capture);
  dem::DemModel plain, boxed;
  ASSERT_TRUE(BuildSortingModel(capture, shapes, &plain).ok());
  const EngineError e = BuildSortingModel(walled, shapes, &boxed);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(boxed.config().walls.plates.size(), plain.config().walls.plates.size() + kContainerWallCount);
  const geometry::Plate& back = boxed.config().walls.plates[plain.config().walls.plates.size() + 2];
  EXPECT_EQ(back.properties.name, "reject_back_wall");
  // Its centre: P0 + l_c/2 along + depth inward, at the bar's mid-span y.
  const Eigen::Vector2d centre = kP0 + 0.0293 * kAlong + 0.10 * kInward;
  EXPECT_NEAR(back.centre.x(), centre.x(), 1e-12);
  EXPECT_NEAR(back.centre.z(), centre.y(), 1e-12);
  EXPECT_NEAR(back.centre.y(), 0.07, 1e-12);
  EXPECT_NEAR(2.0 * back.half_u, 0.0586, 1e-12);
  EXPECT_NEAR(2.0 * back.half_v, 0.16, 1e-12);  // 32 nozzles x 5 mm
  const geometry::Plate& bottom = boxed.config().walls.plates.back();
  EXPECT_EQ(bottom.properties.name, "accept_bottom");
  EXPECT_NEAR(bottom.centre.x(), 0.25, 1e-12);
  EXPECT_NEAR(bottom.centre.z(), -0.25, 1e-12);
  // Walled containers cannot move after the warm-up.
  walled.arrangement_source = ArrangementSource::kOptimiseAtMeasuredVelocity;
  walled.mass_flow = 0.03;  // something to sort, so that the containers are what is refused
  const EngineError refused = ValidateSortingRun(walled);
  EXPECT_EQ(refused.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(refused.message.find("sorting.containers: walled containers need an explicit arrangement"),
            std::string::npos)
      << refused.message;
}

TEST(WalledContainers, IntoTheRejectOpeningIsRejectInBothModels) {
  // 1 cm in front of the opening's centre, 2 m/s along the inward normal.
  const Eigen::Vector2d start = kP0 + 0.0293 * kAlong - 0.01 * kInward;
  const Outcome capture = Throw(ContainerModel::kCapturePlanes, start, 2.0 * kInward);
  const Outcome walled = Throw(ContainerModel::kWalled, start, 2.0 * kInward);
  std::printf("into the reject opening: capture planes %s at %.4f s, walled %s at %.4f s\n", capture.fate.c_str(),
              capture.time, walled.fate.c_str(), walled.time);
  EXPECT_EQ(capture.fate, "reject_container");
  EXPECT_EQ(walled.fate, "reject_container");
  EXPECT_GT(walled.time, capture.time);  // 5 cm deeper
}

TEST(WalledContainers, AtTheRejectBoxFromOutsideIsLostOrARebound) {
  // 1.5 cm below the middle of the reject box's lower wall, 2 m/s straight at it.
  const Eigen::Vector2d start = kP0 + 0.05 * kInward - 0.015 * kAlong;
  const Outcome capture = Throw(ContainerModel::kCapturePlanes, start, 2.0 * kAlong);
  const Outcome walled = Throw(ContainerModel::kWalled, start, 2.0 * kAlong);
  std::printf("at the reject box from outside: capture planes %s at %.4f s, walled %s at %.4f s\n",
              capture.fate.c_str(), capture.time, walled.fate.c_str(), walled.time);
  EXPECT_EQ(capture.fate, "lost");
  EXPECT_LT(capture.time, 0.015);  // on reaching the wall (~7 ms)
  EXPECT_NE(walled.fate, "reject_container");
  EXPECT_GT(walled.time, capture.time + 0.02);  // it bounced off and flew on (into the accept box, 0.21 s)
}

TEST(WalledContainers, DownIntoTheAcceptBoxIsAcceptInBothModels) {
  const Eigen::Vector2d start(0.25, -0.10);
  const Outcome capture = Throw(ContainerModel::kCapturePlanes, start, Eigen::Vector2d(0.0, -1.0));
  const Outcome walled = Throw(ContainerModel::kWalled, start, Eigen::Vector2d(0.0, -1.0));
  std::printf("into the accept box: capture planes %s at %.4f s, walled %s at %.4f s\n", capture.fate.c_str(),
              capture.time, walled.fate.c_str(), walled.time);
  EXPECT_EQ(capture.fate, "accept_container");
  EXPECT_EQ(walled.fate, "accept_container");
  // 5 cm from -0.10 m to the opening, 10 cm to half the box: t = (sqrt(1 + 2 g d) - 1) / g.
  EXPECT_NEAR(capture.time, (std::sqrt(1.0 + 2.0 * 9.81 * 0.05) - 1.0) / 9.81, 2e-3);
  EXPECT_NEAR(walled.time, (std::sqrt(1.0 + 2.0 * 9.81 * 0.10) - 1.0) / 9.81, 2e-3);
}

// The error budget's recheck flights (flight_recheck.h) fly the sample through the same
// walls and fate rules: a rebound off the reject box is rechecked like any other flight.
TEST(WalledContainers, RecheckFlightsSeeTheWalls) {
  SortingRunConfig c = BareConfig(ContainerModel::kWalled);
  c.recheck_sample = 2;
  SortingParticle into;
  into.material = 1;
  into.template_index = 0;
  const Eigen::Vector2d a = kP0 + 0.0293 * kAlong - 0.01 * kInward;
  into.position = Eigen::Vector3d(a.x(), kY, a.y());
  into.velocity = Eigen::Vector3d(2.0 * kInward.x(), 0.0, 2.0 * kInward.y());
  SortingParticle at = into;
  const Eigen::Vector2d b = kP0 + 0.05 * kInward - 0.015 * kAlong;
  at.position = Eigen::Vector3d(b.x(), kY + 0.03, b.y());
  at.velocity = Eigen::Vector3d(2.0 * kAlong.x(), 0.0, 2.0 * kAlong.y());
  c.particles = {into, at};
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(r.fates.size(), 2u);
  EXPECT_EQ(r.fates[0].fate, "reject_container");
  EXPECT_EQ(r.fates[1].fate, "accept_container");
  EXPECT_EQ(r.error_budget.sampled, 2);
  EXPECT_EQ(r.error_budget.fate_changes, 0);
}

}  // namespace
}  // namespace sorter::engine::sorting
