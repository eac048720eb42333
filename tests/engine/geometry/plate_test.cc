#include "engine/geometry/plate.h"

#include <gtest/gtest.h>

#include "engine/geometry/box.h"
#include "engine/geometry/closest_point.h"
#include "engine/geometry/sphere_wall_contact.h"

namespace sorter::engine::geometry {
namespace {

using Eigen::Vector3d;

Plate UnitPlate(PlateSides sides) {
  WallProperties p;
  p.id = WallId{7};
  p.name = "test";
  return MakePlate(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 1.0, 0.5, sides, p);
}

TEST(Plate, NormalAndBox) {
  const Plate p = UnitPlate(PlateSides::kOneSided);
  EXPECT_EQ(p.Normal(), Vector3d::UnitZ());
  const Aabb b = PlateAabb(p);
  EXPECT_EQ(b.min, Vector3d(-1, -0.5, 0));
  EXPECT_EQ(b.max, Vector3d(1, 0.5, 0));
  EXPECT_TRUE(ValidatePlate(p).ok());
}

TEST(Plate, ValidateNamesTheProblem) {
  Plate p = UnitPlate(PlateSides::kOneSided);
  p.half_v = 0.0;
  const Status s = ValidatePlate(p);
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("half-extents"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("test"), std::string::npos) << s.message;
}

TEST(SpherePlateContact, FaceOverlapAndNormalAreExact) {
  WallContact c;
  ASSERT_TRUE(SpherePlateContact({0.25, 0.125, 0.375}, 0.5, UnitPlate(PlateSides::kOneSided), &c));
  EXPECT_EQ(c.depth, 0.125);
  EXPECT_EQ(c.normal, Vector3d::UnitZ());
  EXPECT_EQ(c.point, Vector3d(0.25, 0.125, 0.0));
  EXPECT_EQ(c.wall, WallId{7});
}

TEST(SpherePlateContact, RimContactPointsFromTheEdge) {
  WallContact c;
  // Centre 0.75 beyond the rim at x = 1 and 1 above: distance 1.25.
  ASSERT_TRUE(SpherePlateContact({1.75, 0.0, 1.0}, 1.5, UnitPlate(PlateSides::kOneSided), &c));
  EXPECT_EQ(c.point, Vector3d(1.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(c.depth, 0.25);
  EXPECT_DOUBLE_EQ(c.normal.x(), 0.6);
  EXPECT_DOUBLE_EQ(c.normal.z(), 0.8);
}

TEST(SpherePlateContact, TouchingIsNoContact) {
  WallContact c;
  EXPECT_FALSE(SpherePlateContact({0, 0, 0.5}, 0.5, UnitPlate(PlateSides::kTwoSided), &c));
}

TEST(SpherePlateContact, OneSidedPushesOutFromBehindUpToOneRadius) {
  WallContact c;
  ASSERT_TRUE(SpherePlateContact({0, 0, -0.25}, 0.5, UnitPlate(PlateSides::kOneSided), &c));
  EXPECT_EQ(c.normal, Vector3d::UnitZ());
  EXPECT_EQ(c.depth, 0.75);
  EXPECT_FALSE(SpherePlateContact({0, 0, -0.6}, 0.5, UnitPlate(PlateSides::kOneSided), &c));
  // Behind and beside the rim: nothing.
  EXPECT_FALSE(SpherePlateContact({1.25, 0, -0.1}, 0.5, UnitPlate(PlateSides::kOneSided), &c));
}

TEST(SpherePlateContact, TwoSidedPushesTowardTheCentresSide) {
  WallContact c;
  ASSERT_TRUE(SpherePlateContact({0, 0, -0.25}, 0.5, UnitPlate(PlateSides::kTwoSided), &c));
  EXPECT_EQ(c.normal, -Vector3d::UnitZ());
  EXPECT_EQ(c.depth, 0.25);
}

TEST(Box, OpenContainerHasFiveInwardPlates) {
  BoxSpec spec;
  spec.centre = {1, 2, 3};
  spec.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()));
  spec.half_extents = {0.1, 0.2, 0.3};
  spec.open_top = true;
  spec.properties.id = WallId{10};
  spec.properties.name = "reject";
  std::vector<Plate> plates;
  AppendBoxPlates(spec, &plates);
  ASSERT_EQ(plates.size(), 5u);
  for (const Plate& p : plates) {
    EXPECT_TRUE(ValidatePlate(p).ok()) << p.properties.name;
    EXPECT_GT(p.Normal().dot(spec.centre - p.centre), 0.0) << p.properties.name;
    EXPECT_EQ(p.sides, PlateSides::kOneSided);
  }
  EXPECT_EQ(plates[0].properties.name, "reject/bottom");
  EXPECT_EQ(plates[0].properties.id, WallId{10});
  // A sphere resting inside on the bottom touches the bottom only.
  const Vector3d bottom_centre = spec.centre - 0.3 * spec.orientation.toRotationMatrix().col(2);
  const Vector3d up = spec.orientation.toRotationMatrix().col(2);
  int contacts = 0;
  for (const Plate& p : plates) {
    WallContact c;
    if (SpherePlateContact(bottom_centre + 0.04 * up, 0.05, p, &c)) {
      ++contacts;
      EXPECT_NEAR(c.depth, 0.01, 1e-12);
      EXPECT_NEAR((c.normal - up).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(contacts, 1);
}

TEST(Box, ObstacleFacesOutward) {
  BoxSpec spec;
  spec.half_extents = {1, 1, 1};
  spec.free_side = BoxFreeSide::kOutside;
  std::vector<Plate> plates;
  AppendBoxPlates(spec, &plates);
  ASSERT_EQ(plates.size(), 6u);
  for (const Plate& p : plates) EXPECT_NEAR(p.Normal().dot(p.centre), 1.0, 1e-15);
}

}  // namespace
}  // namespace sorter::engine::geometry
