#include "engine/geometry/sorter_scene_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/geometry/sphere_wall_contact.h"

namespace sorter::engine::geometry {
namespace {

using Eigen::Vector3d;

SceneWalls BuildDefault(double belt_velocity) {
  SorterSceneGeometryConfig c = DefaultSorterSceneGeometryConfig();
  c.belt_velocity = belt_velocity;
  SceneWalls w;
  const Status s = BuildSorterSceneGeometry(c, &w);
  EXPECT_TRUE(s.ok()) << s.message;
  return w;
}

const Plate& ById(const SceneWalls& w, WallId id) {
  for (const Plate& p : w.plates)
    if (p.properties.id == id) return p;
  ADD_FAILURE() << "no wall " << id.value;
  return w.plates.front();
}

TEST(SorterSceneGeometry, BeltIsTheMovingSurface) {
  const SceneWalls w = BuildDefault(1.7);
  ASSERT_EQ(w.plates.size(), 4u);
  const Plate& belt = ById(w, kBeltWallId);
  EXPECT_EQ(belt.properties.material, "conveyor_belt");
  EXPECT_EQ(belt.properties.surface_velocity, Vector3d(1.7, 0, 0));
  EXPECT_EQ(belt.Normal(), Vector3d::UnitZ());
  const Aabb b = PlateAabb(belt);
  EXPECT_NEAR((b.min - Vector3d(-0.554, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.max - Vector3d(0, 0.14, 0)).norm(), 0.0, 1e-15);
  // A sphere resting on the belt touches the belt only.
  int contacts = 0;
  for (const Plate& p : w.plates) {
    WallContact c;
    if (SpherePlateContact({-0.3, 0.07, 0.0019}, 0.002, p, &c)) {
      ++contacts;
      EXPECT_EQ(c.wall, kBeltWallId);
    }
  }
  EXPECT_EQ(contacts, 1);
}

TEST(SorterSceneGeometry, ChuteLowerEdgeAndSlope) {
  const SceneWalls w = BuildDefault(1.1);
  const Plate& chute = ById(w, kChuteWallId);
  EXPECT_EQ(chute.properties.material, "sorter_wall");
  EXPECT_EQ(chute.properties.surface_velocity, Vector3d::Zero());
  Vector3d c[4];
  PlateCorners(chute, c);
  // Corners 1 and 2 are at +u, the downslope end.
  for (int k : {1, 2}) {
    EXPECT_NEAR(c[k].x(), -0.50, 1e-15);
    EXPECT_NEAR(c[k].z(), 0.02, 1e-15);
  }
  EXPECT_NEAR(c[1].y(), 0.0, 1e-15);
  EXPECT_NEAR(c[2].y(), 0.14, 1e-15);
  const Vector3d down = c[1] - c[0];
  EXPECT_NEAR(down.norm(), 0.20, 1e-15);
  EXPECT_NEAR(std::atan2(-down.z(), down.x()) * 180.0 / std::acos(-1.0), 45.0, 1e-12);
  // Free side up and downstream.
  EXPECT_GT(chute.Normal().z(), 0.0);
  EXPECT_GT(chute.Normal().x(), 0.0);
}

TEST(SorterSceneGeometry, SideWallsStandOnBothBeltEdges) {
  const SceneWalls w = BuildDefault(1.1);
  for (WallId id : {kLeftSideWallId, kRightSideWallId}) {
    const Plate& p = ById(w, id);
    EXPECT_EQ(p.properties.material, "sorter_wall");
    EXPECT_EQ(p.sides, PlateSides::kTwoSided);
    const Aabb b = PlateAabb(p);
    EXPECT_NEAR(b.min.z(), 0.0, 1e-15);
    EXPECT_NEAR(b.max.z(), 0.05, 1e-15);
    EXPECT_NEAR(b.min.x(), -0.554, 1e-15);
    EXPECT_NEAR(b.max.x(), 0.0, 1e-15);
    const double y = id == kLeftSideWallId ? 0.0 : 0.14;
    EXPECT_NEAR(b.min.y(), y, 1e-15);
    EXPECT_NEAR(b.max.y(), y, 1e-15);
  }
  // A sphere against the y = 0 wall is pushed in +y.
  WallContact c;
  ASSERT_TRUE(SpherePlateContact({-0.2, 0.001, 0.01}, 0.002, ById(w, kLeftSideWallId), &c));
  EXPECT_NEAR((c.normal - Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(c.depth, 0.001, 1e-15);
}

TEST(SorterSceneGeometry, InvalidConfigNamesTheField) {
  SorterSceneGeometryConfig c = DefaultSorterSceneGeometryConfig();
  c.chute_length = -1.0;
  SceneWalls w;
  const Status s = BuildSorterSceneGeometry(c, &w);
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("chute_length"), std::string::npos) << s.message;
  c = DefaultSorterSceneGeometryConfig();
  c.chute_angle_deg = 90.0;
  EXPECT_FALSE(BuildSorterSceneGeometry(c, &w).ok());
}

}  // namespace
}  // namespace sorter::engine::geometry
