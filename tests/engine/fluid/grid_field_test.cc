// The grid field: trilinear interpolation is exact for a field linear in each coordinate,
// the closed grid box is the coupling region, and malformed arrays are refused by name.
#include "engine/fluid/grid_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace sorter::engine::fluid {
namespace {

// u(p) = A p + b plus a trilinear cross term in the first component: trilinear
// interpolation reproduces both exactly.
Eigen::Vector3d Linear(const Eigen::Vector3d& p) {
  Eigen::Matrix3d a;
  a << 3.0, -1.0, 2.0,  //
      0.5, 4.0, -2.5,   //
      -1.5, 0.25, 1.0;
  Eigen::Vector3d u = a * p + Eigen::Vector3d(10.0, -20.0, 5.0);
  u.x() += 7.0e3 * p.x() * p.y() * p.z();
  return u;
}

GridFieldData Sampled(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z) {
  GridFieldData d{x, y, z, {}};
  for (double xi : x)
    for (double yj : y)
      for (double zk : z) {
        const Eigen::Vector3d u = Linear({xi, yj, zk});
        d.u.insert(d.u.end(), {u.x(), u.y(), u.z()});
      }
  return d;
}

TEST(GridField, TrilinearInterpolationIsExactForAMultilinearField) {
  // A non-uniform grid, so that a wrong cell lookup or weight shows.
  std::shared_ptr<const GridField> field;
  ASSERT_TRUE(GridField::Create(Sampled({0.0, 0.01, 0.015, 0.04, 0.1}, {-0.0025, -0.001, 0.0025}, {-0.02, 0.0, 0.005, 0.02}),
                                &field)
                  .ok());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.1), uy(-0.0025, 0.0025), uz(-0.02, 0.02);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    Eigen::Vector3d u;
    ASSERT_TRUE(field->Velocity(p, &u));
    // Exact up to rounding of values of order 10 m/s.
    EXPECT_LT((u - Linear(p)).norm(), 1e-12) << p.transpose();
  }
  // Nodes and box corners come back as stored.
  Eigen::Vector3d u;
  ASSERT_TRUE(field->Velocity({0.1, 0.0025, 0.02}, &u));
  EXPECT_EQ(u, field->NodeVelocity(4, 2, 3));
  ASSERT_TRUE(field->Velocity({0.015, -0.001, 0.0}, &u));
  EXPECT_EQ(u, field->NodeVelocity(2, 1, 1));
}

TEST(GridField, OutsideTheGridThereIsNoAir) {
  std::shared_ptr<const GridField> field;
  ASSERT_TRUE(GridField::Create(Sampled({0.0, 0.1}, {-0.0025, 0.0025}, {-0.02, 0.02}), &field).ok());
  const Eigen::Vector3d untouched(1.0, 2.0, 3.0);
  Eigen::Vector3d u = untouched;
  EXPECT_FALSE(field->Velocity({-1e-12, 0.0, 0.0}, &u));
  EXPECT_FALSE(field->Velocity({0.05, 0.0026, 0.0}, &u));
  EXPECT_FALSE(field->Velocity({0.05, 0.0, -0.0201}, &u));
  EXPECT_FALSE(field->Velocity({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, &u));
  EXPECT_EQ(u, untouched);
  const Aabb box = field->LocalBounds();
  EXPECT_EQ(box.min, Eigen::Vector3d(0.0, -0.0025, -0.02));
  EXPECT_EQ(box.max, Eigen::Vector3d(0.1, 0.0025, 0.02));
}

TEST(GridField, RefusesMalformedArraysByName) {
  std::shared_ptr<const GridField> field;
  GridFieldData d = Sampled({0.0, 0.1}, {-0.0025, 0.0025}, {-0.02, 0.02});
  d.u.pop_back();
  EXPECT_EQ(GridField::Create(d, &field).message, "grid.u: has 23 values, needs 3 nx ny nz = 24");

  d = Sampled({0.0, 0.1}, {-0.0025, 0.0025}, {-0.02, 0.02});
  d.u[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(GridField::Create(d, &field).message, "grid.u: value 5 is not finite");

  EXPECT_EQ(GridField::Create(Sampled({0.0, 0.1}, {0.0}, {-0.02, 0.02}), &field).message,
            "grid.y: needs at least 2 nodes, has 1");
  EXPECT_EQ(GridField::Create(Sampled({0.0, 0.1}, {-0.0025, 0.0025}, {-0.02, 0.01, 0.01}), &field).message,
            "grid.z: must be strictly increasing (grid.z[2] = 0.01 <= grid.z[1] = 0.01)");
  EXPECT_EQ(GridField::Create(Sampled({0.0, std::nan(""), 0.2}, {-0.0025, 0.0025}, {-0.02, 0.02}), &field).message,
            "grid.x: value 1 is not finite");
  EXPECT_EQ(field, nullptr);
}

}  // namespace
}  // namespace sorter::engine::fluid
