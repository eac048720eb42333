#include "engine/adjust/sorter_geometry_2d.h"

#include <gtest/gtest.h>

namespace sorter::engine {
namespace {

TEST(RejectOpening, FollowsTheDocumentedAngleConvention) {
  RejectContainerPlacement c;
  c.x = 0.1;
  c.z = 0.0;
  c.opening_angle_deg = 60.0;
  const OpeningLine o = RejectOpening(c);
  // Leaning back toward the belt: P1 is upstream (-x) and above P0.
  EXPECT_LT(o.along.x(), 0.0);
  EXPECT_GT(o.along.y(), 0.0);
  EXPECT_NEAR(o.along.dot(o.inward), 0.0, 1e-15);
  // With alpha + beta = 90 the opening faces a jet of elevation beta squarely.
  const double beta = 30.0 * 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(o.inward.dot(Eigen::Vector2d(std::cos(beta), std::sin(beta))), 1.0, 1e-12);
}

TEST(Quad, SignedDistanceAndGap) {
  const Quad unit = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  EXPECT_NEAR(SignedDistanceToQuad({0.5, 0.5}, unit), -0.5, 1e-15);
  EXPECT_NEAR(SignedDistanceToQuad({2.0, 0.5}, unit), 1.0, 1e-15);
  const Quad right = {Eigen::Vector2d(1.5, 0), Eigen::Vector2d(2.5, 0), Eigen::Vector2d(2.5, 1),
                      Eigen::Vector2d(1.5, 1)};
  EXPECT_NEAR(QuadGap(unit, right), 0.5, 1e-15);
  const Quad overlapping = {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1.5, 0.5), Eigen::Vector2d(1.5, 1.5),
                            Eigen::Vector2d(0.5, 1.5)};
  EXPECT_EQ(QuadGap(unit, overlapping), 0.0);
}

}  // namespace
}  // namespace sorter::engine
