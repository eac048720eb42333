// The drum's mantle: tangent to the circle, normals to the axis, surface velocity omega x r.
#include "engine/dem/calibration/drum_walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine::dem {
namespace {

TEST(DrumWalls, MantleIsTangentMovesAtRimSpeedAndCapsAreFixed) {
  DrumWallsConfig c;
  c.radius = 0.1;
  c.depth = 0.04;
  c.segments = 36;
  c.omega = 2.0;
  c.axis_xz = Eigen::Vector2d(0.3, -0.1);
  c.wall_material = "SW";
  const geometry::SceneWalls walls = BuildDrumWalls(c);
  ASSERT_EQ(walls.plates.size(), 38u);
  const Eigen::Vector3d axis(0.3, 0.02, -0.1);
  for (int k = 0; k < 36; ++k) {
    const geometry::Plate& p = walls.plates[k];
    EXPECT_EQ(geometry::ValidatePlate(p).code, geometry::StatusCode::kOk) << k;
    const Eigen::Vector3d to_axis = axis - p.centre;
    EXPECT_NEAR(to_axis.norm(), 0.1, 1e-12);                       // middle on the circle
    EXPECT_NEAR(p.Normal().dot(to_axis.normalized()), 1.0, 1e-12);  // faces the axis
    const Eigen::Vector3d expected = Eigen::Vector3d(0.0, 2.0, 0.0).cross(p.centre - axis);
    EXPECT_NEAR((p.properties.surface_velocity - expected).norm(), 0.0, 1e-12);
    EXPECT_NEAR(p.properties.surface_velocity.norm(), 0.2, 1e-12);  // omega R
    EXPECT_NEAR(p.properties.surface_velocity.dot(p.Normal()), 0.0, 1e-12);  // in the plane
    EXPECT_EQ(p.properties.material, "SW");
    EXPECT_EQ(p.properties.id.value, k);
    EXPECT_NEAR(p.half_v, 0.02, 1e-15);
  }
  // At -x the mantle moves up (omega > 0 about +y).
  const geometry::Plate& left = walls.plates[18];  // phi = pi
  EXPECT_GT(left.properties.surface_velocity.z(), 0.19);
  for (int side = 0; side < 2; ++side) {
    const geometry::Plate& cap = walls.plates[36 + side];
    EXPECT_EQ(cap.properties.material, kDrumEndMaterial);
    EXPECT_EQ(cap.properties.surface_velocity, Eigen::Vector3d::Zero());
    EXPECT_NEAR(cap.Normal().y(), side == 0 ? 1.0 : -1.0, 1e-12);  // toward the bed
    EXPECT_NEAR(cap.centre.y(), side == 0 ? 0.0 : 0.04, 1e-15);
  }
}

}  // namespace
}  // namespace sorter::engine::dem
