#include "engine/dem/clump/direction_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine {
namespace {

TEST(DirectionTable, IcosphereHasTheKnownVertexAndFaceCounts) {
  const int vertices[] = {12, 42, 162, 642};
  for (int level = 0; level < 4; ++level) {
    const DirectionTable t = DirectionTable::Icosphere(level);
    EXPECT_EQ(t.size(), vertices[level]);
    EXPECT_EQ(static_cast<int>(t.faces().size()), 20 << (2 * level));
  }
}

TEST(DirectionTable, VerticesAreUnitAndComeInAntipodalPairs) {
  const DirectionTable t = DirectionTable::Icosphere(2);
  for (const auto& d : t.directions()) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    double best = 1.0;
    for (const auto& e : t.directions()) best = std::min(best, (d + e).norm());
    EXPECT_LT(best, 1e-14);  // -d is a vertex too (rounding only)
  }
}

TEST(DirectionTable, InterpolationIsExactAtVerticesAndBarycentricBetween) {
  const DirectionTable t = DirectionTable::Icosphere(2);
  std::vector<double> values(t.size());
  for (int i = 0; i < t.size(); ++i) values[i] = 1.0 + 0.1 * i;
  for (int i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(t.Interpolate(values, t.direction(i)), values[i], 1e-12);
  }
  // Between vertices the weights are >= 0, sum to 1 and reproduce the direction: the
  // weighted vertices point along the query (to rounding).
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d d(std::sin(1.3 * k), std::cos(0.7 * k + 0.2), std::sin(0.37 * k + 1.0));
    std::array<int, 3> v;
    Eigen::Vector3d w;
    t.Locate(d, &v, &w);
    EXPECT_GE(w.minCoeff(), 0.0);
    EXPECT_NEAR(w.sum(), 1.0, 1e-14);
    const Eigen::Vector3d p = w[0] * t.direction(v[0]) + w[1] * t.direction(v[1]) +
                              w[2] * t.direction(v[2]);
    EXPECT_NEAR(p.normalized().dot(d.normalized()), 1.0, 1e-12);
  }
}

TEST(DirectionTable, ConstantValuesInterpolateToTheConstant) {
  const DirectionTable t = DirectionTable::Icosphere(1);
  const std::vector<double> values(t.size(), 3.25);
  EXPECT_NEAR(t.Interpolate(values, Eigen::Vector3d(0.3, -0.8, 0.1)), 3.25, 1e-14);
}

}  // namespace
}  // namespace sorter::engine
