#include "engine/geometry/closest_point.h"

#include <gtest/gtest.h>

#include <random>

namespace sorter::engine::geometry {
namespace {

using Eigen::Vector3d;

// Right triangle in z = 0 with legs of 4: all region tests below have exact answers
// (integer dot products, divisions by powers of two).
const Vector3d kA(0, 0, 0), kB(4, 0, 0), kC(0, 4, 0);

void ExpectRegion(const Vector3d& p, const Vector3d& expected, TriangleFeature feature) {
  const TriangleClosestPoint r = ClosestPointOnTriangle(p, kA, kB, kC);
  EXPECT_EQ(r.point, expected) << "p = " << p.transpose() << " got " << r.point.transpose();
  EXPECT_EQ(r.feature, feature) << "p = " << p.transpose();
}

TEST(ClosestPointOnTriangle, VertexRegions) {
  ExpectRegion({-1, -1, 3}, kA, TriangleFeature::kVertexA);
  ExpectRegion({5, -1, 2}, kB, TriangleFeature::kVertexB);
  ExpectRegion({-1, 5, -2}, kC, TriangleFeature::kVertexC);
}

TEST(ClosestPointOnTriangle, EdgeRegions) {
  ExpectRegion({1, -2, 3}, {1, 0, 0}, TriangleFeature::kEdgeAB);
  ExpectRegion({3, 3, 1}, {2, 2, 0}, TriangleFeature::kEdgeBC);
  ExpectRegion({-2, 1, 1}, {0, 1, 0}, TriangleFeature::kEdgeCA);
}

TEST(ClosestPointOnTriangle, FaceRegionFromBothSides) {
  ExpectRegion({1, 1, 5}, {1, 1, 0}, TriangleFeature::kFace);
  ExpectRegion({1, 2, -3}, {1, 2, 0}, TriangleFeature::kFace);
}

TEST(ClosestPointOnTriangle, NoSampledPointOfATiltedTriangleIsCloser) {
  const Vector3d a(0.1, -0.3, 0.2), b(0.7, 0.2, -0.1), c(-0.2, 0.5, 0.6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5), w(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const double d = (p - ClosestPointOnTriangle(p, a, b, c).point).norm();
    for (int k = 0; k < 200; ++k) {
      double s = w(rng), t = w(rng);
      if (s + t > 1.0) s = 1.0 - s, t = 1.0 - t;
      const Vector3d q = a + s * (b - a) + t * (c - a);
      ASSERT_LE(d, (p - q).norm() + 1e-12);
    }
  }
}

TEST(ClosestPointOnSegment, ClampsToEnds) {
  const Vector3d a(0, 0, 0), b(2, 0, 0);
  EXPECT_EQ(ClosestPointOnSegment({-1, 1, 0}, a, b), a);
  EXPECT_EQ(ClosestPointOnSegment({3, 1, 0}, a, b), b);
  EXPECT_EQ(ClosestPointOnSegment({0.5, 1, 7}, a, b), Vector3d(0.5, 0, 0));
}

}  // namespace
}  // namespace sorter::engine::geometry
