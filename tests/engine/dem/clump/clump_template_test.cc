#include "engine/dem/clump/clump_template.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sorter::engine {
namespace {

ClumpTemplate Spheres(int n, double radius) {
  ClumpTemplate t;
  t.name = "probe";
  t.material = "brick";
  for (int i = 0; i < n; ++i) {
    t.offsets.emplace_back(1e-3 * i, 0.0, 0.0);
    t.radii.push_back(radius);
  }
  return t;
}

TEST(ValidateClumpTemplate, AcceptsOneToTwentySpheres) {
  EXPECT_EQ(ValidateClumpTemplate(Spheres(1, 1e-3)), "");
  EXPECT_EQ(ValidateClumpTemplate(Spheres(20, 1e-3)), "");
}

TEST(ValidateClumpTemplate, RefusesTwentyOneSpheresNamingTheTemplate) {
  const std::string e = ValidateClumpTemplate(Spheres(21, 1e-3));
  EXPECT_NE(e.find("'probe'"), std::string::npos) << e;
  EXPECT_NE(e.find("21 spheres"), std::string::npos) << e;
}

TEST(ValidateClumpTemplate, RefusesNoSpheres) {
  EXPECT_NE(ValidateClumpTemplate(Spheres(0, 1e-3)), "");
}

TEST(ValidateClumpTemplate, RefusesZeroNegativeAndNonFiniteRadii) {
  EXPECT_NE(ValidateClumpTemplate(Spheres(3, 0.0)).find("radius"), std::string::npos);
  EXPECT_NE(ValidateClumpTemplate(Spheres(3, -1e-3)), "");
  EXPECT_NE(ValidateClumpTemplate(Spheres(3, std::numeric_limits<double>::quiet_NaN())), "");
  EXPECT_NE(ValidateClumpTemplate(Spheres(3, std::numeric_limits<double>::infinity())), "");
}

TEST(ValidateClumpTemplate, RefusesNonFiniteOffsetsAndMismatchedArrays) {
  ClumpTemplate t = Spheres(2, 1e-3);
  t.offsets[1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ValidateClumpTemplate(t), "");
  t = Spheres(2, 1e-3);
  t.radii.pop_back();
  EXPECT_NE(ValidateClumpTemplate(t), "");
}

TEST(ClumpBounds, EnclosesEverySphere) {
  ClumpTemplate t = Spheres(3, 1e-3);
  t.radii[2] = 2e-3;
  Eigen::Vector3d lo, hi;
  ClumpBounds(t, &lo, &hi);
  EXPECT_DOUBLE_EQ(lo.x(), -1e-3);
  EXPECT_DOUBLE_EQ(hi.x(), 4e-3);
  EXPECT_DOUBLE_EQ(lo.y(), -2e-3);
  EXPECT_DOUBLE_EQ(hi.z(), 2e-3);
}

}  // namespace
}  // namespace sorter::engine
