// The lifted cylinder's columns: apart from each other and the floor, tight enough to hold
// the fill, and put on their path by the forcing.
#include "engine/dem/calibration/lifted_cylinder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::dem {
namespace {

TEST(LiftedCylinder, ColumnsStandApartOnTheRingAboveTheFloor) {
  CylinderOfSpheres c;
  c.inner_radius = 0.03;
  c.height = 0.15;  // 30 spheres of 2.5 mm: two stacked clumps per column
  c.sphere_radius = 2.5e-3;
  const CylinderLayout layout = LayOutCylinder(c);
  EXPECT_LE(layout.spheres_per_column, 20);
  EXPECT_GE(layout.spheres_per_column * 2 * 2.02 * 2.5e-3, 0.15);
  const ClumpShape shape = ColumnShape(layout.spheres_per_column, 2.5e-3, 2e9, 0);
  EXPECT_NEAR(shape.offsets.front().z(), -shape.offsets.back().z(), 1e-15);  // centred at the COM
  // Neighbours are apart (gap > 0), and the gap is far below a 2.5 mm particle.
  EXPECT_GT(layout.column_gap, 0.0);
  EXPECT_LT(layout.column_gap, 1e-3);
  double lowest = 1e9;
  for (size_t i = 0; i < layout.centres.size(); ++i) {
    EXPECT_NEAR(std::hypot(layout.centres[i].x(), layout.centres[i].y()), 0.03 + 2.5e-3, 1e-12);
    lowest = std::min(lowest, layout.centres[i].z() + shape.offsets.front().z());
    for (size_t j = i + 1; j < layout.centres.size(); ++j) {
      // Spheres of two columns never touch: centres of the same height at least 2 r apart.
      const Eigen::Vector3d d = layout.centres[i] - layout.centres[j];
      if (std::abs(d.z()) < 1e-12) {
        EXPECT_GT(d.norm(), 2.0 * 2.5e-3) << i << " " << j;
      }
    }
  }
  EXPECT_NEAR(lowest, 1.1 * 2.5e-3, 1e-12);  // bottom sphere 0.1 r_w above the floor
}

TEST(LiftedCylinder, ForcingHoldsThenLiftsOnlyTheColumns) {
  DemState s;
  for (uint32_t id : {5u, 6u, 9u}) {
    s.id.push_back(id);
    s.position.emplace_back(1.0, 2.0, 3.0);
    s.velocity.emplace_back(0.5, 0.5, 0.5);
    s.orientation.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
    s.body_rate.emplace_back(1.0, 1.0, 1.0);
  }
  CylinderLift lift(5, {Eigen::Vector3d(0.0, 0.0, 0.1), Eigen::Vector3d(0.1, 0.0, 0.1)}, 1.0, 0.05);
  lift.Apply(0.5, 0.01, &s);  // before the lift: back at rest
  EXPECT_EQ(s.position[0], Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_EQ(s.velocity[1], Eigen::Vector3d::Zero());
  EXPECT_EQ(s.body_rate[0], Eigen::Vector3d::Zero());
  EXPECT_TRUE(s.orientation[1].isApprox(Eigen::Quaterniond::Identity(), 0.0));
  EXPECT_EQ(s.position[2], Eigen::Vector3d(1.0, 2.0, 3.0));  // id 9 is a particle: untouched
  lift.Apply(1.99, 0.01, &s);  // the state after this step is at t = 2: risen 0.05 m
  EXPECT_NEAR(s.position[1].z(), 0.15, 1e-12);
  EXPECT_EQ(s.velocity[0], Eigen::Vector3d(0.0, 0.0, 0.05));
  EXPECT_NEAR(lift.Lift(3.0), 0.1, 1e-15);
}

}  // namespace
}  // namespace sorter::engine::dem
