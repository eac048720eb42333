// The capture-plane containers (engine/sorting/run/container_capture.h) against hand-built
// centre paths in the x-z plane, on the default arrangement's containers:
//   reject pivot P0 = (0.12, -0.02) m, alpha = 60.4 deg, l_c = 0.0586 m, depth 0.10 m:
//     along  = (-cos alpha, sin alpha) = (-0.49394, 0.86949)   (P0 -> P1)
//     inward = ( sin alpha, cos alpha) = ( 0.86949, 0.49394)
//     opening centre M = P0 + l_c/2 along = (0.105527, 0.005476) m
//   accept opening z = -0.15 m, centred at x = 0.25 m, 0.06 m wide;
//   both 0.02 .. 0.12 m across the belt (y).
// Each path is one step of a centre (from -> to), 4 mm long or less.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/sorting/run/container_capture.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kAlpha = 60.4 * std::numbers::pi / 180.0;

ContainerCaptureConfig DefaultContainers() {
  ContainerCaptureConfig c;
  c.reject = RejectContainerPlacement{};  // P0 (0.12, -0.02), 60.4 deg, 0.0586 m, 0.10 m deep
  c.accept = AcceptContainerPlacement{};  // z -0.15, 0.06 m wide, 0.10 m deep
  c.accept_x = 0.25;
  c.y_min = 0.02;
  c.y_max = 0.12;
  return c;
}

// x-z point at y = 0.07 (mid-width).
Eigen::Vector3d At(double x, double z, double y = 0.07) { return Eigen::Vector3d(x, y, z); }

const Eigen::Vector2d kAlong(-std::cos(kAlpha), std::sin(kAlpha));
const Eigen::Vector2d kInward(std::sin(kAlpha), std::cos(kAlpha));
const Eigen::Vector2d kP0(0.12, -0.02);

Eigen::Vector3d OnReject(double along_m, double inward_m, double y = 0.07) {
  const Eigen::Vector2d p = kP0 + along_m * kAlong + inward_m * kInward;
  return At(p.x(), p.y(), y);
}

TEST(ContainerCapture, TheHandGeometryIsTheAdjustmentModels) {
  const ContainerCapture cap(DefaultContainers());
  EXPECT_NEAR(cap.reject_opening().p0.x(), 0.12, 1e-15);
  EXPECT_NEAR(cap.reject_opening().along.x(), -0.49394, 1e-5);
  EXPECT_NEAR(cap.reject_opening().along.y(), 0.86949, 1e-5);
  EXPECT_NEAR(cap.reject_opening().inward.x(), 0.86949, 1e-5);
  EXPECT_NEAR(cap.reject_opening().inward.y(), 0.49394, 1e-5);
  const Eigen::Vector3d m = OnReject(0.0293, 0.0);
  EXPECT_NEAR(m.x(), 0.105527, 1e-6);
  EXPECT_NEAR(m.z(), 0.005476, 1e-6);
}

TEST(ContainerCapture, ACentreCrossingTheRejectOpeningInwardIsReject) {
  const ContainerCapture cap(DefaultContainers());
  // Through the opening's centre, along the inward normal, 2 mm either side.
  EXPECT_EQ(cap.Classify(OnReject(0.0293, -0.002), OnReject(0.0293, 0.002)), Capture::kReject);
  // A slanted step (a deflected particle moving down and downstream) near each end.
  EXPECT_EQ(cap.Classify(OnReject(0.001, -0.001) + At(-0.001, 0.001, 0.0), OnReject(0.001, 0.001)), Capture::kReject);
  EXPECT_EQ(cap.Classify(OnReject(0.0580, -0.001), OnReject(0.0580, 0.002)), Capture::kReject);
  Fate fate = Fate::kLost;
  ASSERT_TRUE(FateOfCapture(Capture::kReject, &fate));
  EXPECT_EQ(fate, Fate::kRejectContainer);
  // Outward (leaving through the opening), or beside the opening's ends, or beside the
  // containers' width in y: no capture.
  EXPECT_EQ(cap.Classify(OnReject(0.0293, 0.002), OnReject(0.0293, -0.002)), Capture::kNone);
  EXPECT_EQ(cap.Classify(OnReject(0.0650, -0.002), OnReject(0.0650, 0.002)), Capture::kNone);   // above P1
  EXPECT_EQ(cap.Classify(OnReject(-0.0050, -0.002), OnReject(-0.0050, 0.002)), Capture::kNone);  // below P0
  EXPECT_EQ(cap.Classify(OnReject(0.0293, -0.002, 0.01), OnReject(0.0293, 0.002, 0.01)), Capture::kNone);
}

TEST(ContainerCapture, HittingTheRejectBoxFromOutsideIsLost) {
  const ContainerCapture cap(DefaultContainers());
  // Through the lower wall (the side from P0 along the inward normal), from below: the
  // centre enters the box 5 cm behind the opening.
  EXPECT_EQ(cap.Classify(OnReject(-0.002, 0.05), OnReject(0.002, 0.05)), Capture::kRejectWall);
  // Through the back wall (0.10 m behind the opening), from behind.
  EXPECT_EQ(cap.Classify(OnReject(0.03, 0.102), OnReject(0.03, 0.098)), Capture::kRejectWall);
  // Through the upper wall (from P1 inward), from above.
  EXPECT_EQ(cap.Classify(OnReject(0.0606, 0.03), OnReject(0.0566, 0.03)), Capture::kRejectWall);
  Fate fate = Fate::kRejectContainer;
  ASSERT_TRUE(FateOfCapture(Capture::kRejectWall, &fate));
  EXPECT_EQ(fate, Fate::kLost);
  // Moving about inside the box (already captured or never) decides nothing.
  EXPECT_EQ(cap.Classify(OnReject(0.02, 0.03), OnReject(0.03, 0.04)), Capture::kNone);
}

TEST(ContainerCapture, PassingDownThroughTheAcceptOpeningIsAccept) {
  const ContainerCapture cap(DefaultContainers());
  EXPECT_EQ(cap.Classify(At(0.26, -0.149), At(0.262, -0.151)), Capture::kAccept);
  // The crossing point is interpolated: this step starts outside the opening's x range
  // (0.22 .. 0.28) and crosses z = -0.15 at x = 0.2795, inside.
  EXPECT_EQ(cap.Classify(At(0.2790, -0.149), At(0.2800, -0.151)), Capture::kAccept);
  Fate fate = Fate::kLost;
  ASSERT_TRUE(FateOfCapture(Capture::kAccept, &fate));
  EXPECT_EQ(fate, Fate::kAcceptContainer);
  // Upward, beside the opening, or beside the width in y: no capture.
  EXPECT_EQ(cap.Classify(At(0.26, -0.151), At(0.26, -0.149)), Capture::kNone);
  EXPECT_EQ(cap.Classify(At(0.30, -0.149), At(0.30, -0.151)), Capture::kNone);
  EXPECT_EQ(cap.Classify(At(0.21, -0.149), At(0.21, -0.151)), Capture::kNone);
  EXPECT_EQ(cap.Classify(At(0.26, -0.149, 0.125), At(0.26, -0.151, 0.125)), Capture::kNone);
}

TEST(ContainerCapture, APathThatMissesBothIsLeftToTheDomainAndCountsLostThere) {
  const ContainerCapture cap(DefaultContainers());
  // Falling between the reject box and the accept opening, then past the accept opening
  // downstream, down to below both containers: no step decides a fate, so the particle
  // flies on until the DEM domain (whose floor BuildSortingModel puts below both boxes)
  // removes it, and the run records that removal as lost.
  const double x = 0.30;
  for (double z = 0.0; z > cap.lowest_z() - 0.01; z -= 0.002) {
    EXPECT_EQ(cap.Classify(At(x, z), At(x + 0.0002, z - 0.002)), Capture::kNone) << z;
  }
  // Off the belt's side: the centre never is across the containers' width.
  EXPECT_EQ(cap.Classify(OnReject(0.0293, -0.002, -0.01), OnReject(0.0293, 0.002, -0.01)), Capture::kNone);
  EXPECT_EQ(cap.Classify(At(0.25, -0.149, 0.15), At(0.25, -0.151, 0.15)), Capture::kNone);
  Fate fate = Fate::kAcceptContainer;
  EXPECT_FALSE(FateOfCapture(Capture::kNone, &fate));
  EXPECT_EQ(fate, Fate::kAcceptContainer);  // untouched
  // The bounds the domain is built from: P0 is the reject box's lowest point (its inward
  // normal points up), so the accept opening is the lowest; the accept opening's far edge
  // (0.28 m) reaches further than the box's far corner P0 + 0.10 inward (0.207 m).
  EXPECT_NEAR(cap.lowest_z(), -0.15, 1e-12);
  EXPECT_NEAR(cap.furthest_x(), 0.28, 1e-12);
  EXPECT_LT(0.12 + 0.10 * std::sin(kAlpha), 0.28);
}

}  // namespace
}  // namespace sorter::engine::sorting

namespace sorter::engine::sorting {
namespace {

// The walled model's fate rules (container_capture.h "Walled"): capture planes half a box
// deep, no "reject_wall" (walls keep particles out instead).
ContainerCaptureConfig WalledContainers() {
  ContainerCaptureConfig c = DefaultContainers();
  c.model = ContainerModel::kWalled;
  return c;
}

TEST(WalledContainerCapture, RejectIsHalfABoxBehindTheOpening) {
  const ContainerCapture cap(WalledContainers());
  // Through the opening itself: not yet (the particle may still rebound off a rim).
  EXPECT_EQ(cap.Classify(OnReject(0.0293, -0.002), OnReject(0.0293, 0.002)), Capture::kNone);
  // Through the plane 0.05 m behind it, inward, between the side walls: reject.
  EXPECT_EQ(cap.Classify(OnReject(0.0293, 0.048), OnReject(0.0293, 0.052)), Capture::kReject);
  EXPECT_EQ(cap.Classify(OnReject(0.0010, 0.049), OnReject(0.0010, 0.051)), Capture::kReject);
  // Outward through it (a rebound off the back wall), beside the walls, or beside the
  // width in y: nothing.
  EXPECT_EQ(cap.Classify(OnReject(0.0293, 0.052), OnReject(0.0293, 0.048)), Capture::kNone);
  EXPECT_EQ(cap.Classify(OnReject(0.0650, 0.048), OnReject(0.0650, 0.052)), Capture::kNone);
  EXPECT_EQ(cap.Classify(OnReject(0.0293, 0.048, 0.13), OnReject(0.0293, 0.052, 0.13)), Capture::kNone);
  // Entering the box through its lower wall is no capture either (the DEM wall is there).
  EXPECT_EQ(cap.Classify(OnReject(-0.002, 0.03), OnReject(0.002, 0.03)), Capture::kNone);
}

TEST(WalledContainerCapture, AcceptIsHalfABoxBelowTheOpening) {
  const ContainerCapture cap(WalledContainers());
  EXPECT_EQ(cap.Classify(At(0.26, -0.149), At(0.262, -0.151)), Capture::kNone);   // the opening
  EXPECT_EQ(cap.Classify(At(0.26, -0.199), At(0.262, -0.201)), Capture::kAccept);  // z_acc - depth/2
  EXPECT_EQ(cap.Classify(At(0.26, -0.201), At(0.26, -0.199)), Capture::kNone);     // upward
  EXPECT_EQ(cap.Classify(At(0.29, -0.199), At(0.29, -0.201)), Capture::kNone);     // outside the walls
  // The accept box's bottom is a wall now: the lowest point the domain must hold.
  EXPECT_NEAR(cap.lowest_z(), -0.25, 1e-12);
}

}  // namespace
}  // namespace sorter::engine::sorting
