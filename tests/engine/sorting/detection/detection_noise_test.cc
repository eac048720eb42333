// Detection noise: perfect detection leaves measurements and the generator untouched; a
// seed reproduces the noise; position errors and class flips have the configured
// statistics.
#include "engine/sorting/detection/detection_noise.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::sorting {
namespace {

const Measurement kTrue{3, -0.05, 0.07, 0.006, true};

TEST(ApplyNoise, PerfectDetectionChangesNothing) {
  std::mt19937_64 rng(5), untouched(5);
  Measurement m = kTrue;
  ApplyNoise(DetectionNoise{}, &m, &rng);
  EXPECT_EQ(m.x, kTrue.x);
  EXPECT_EQ(m.y, kTrue.y);
  EXPECT_EQ(m.reject, kTrue.reject);
  EXPECT_EQ(rng, untouched);
}

TEST(ApplyNoise, SameSeedSameNoise) {
  const DetectionNoise noise{5e-4, 0.2, 9};
  std::mt19937_64 a(noise.seed), b(noise.seed);
  for (int k = 0; k < 100; ++k) {
    Measurement ma = kTrue, mb = kTrue;
    ApplyNoise(noise, &ma, &a);
    ApplyNoise(noise, &mb, &b);
    ASSERT_EQ(ma.x, mb.x);
    ASSERT_EQ(ma.y, mb.y);
    ASSERT_EQ(ma.reject, mb.reject);
  }
}

TEST(ApplyNoise, HasTheConfiguredStatistics) {
  const DetectionNoise noise{5e-4, 0.1, 21};
  std::mt19937_64 rng(noise.seed);
  const int n = 40000;
  double sum_x = 0.0, sum_xx = 0.0, sum_y = 0.0, sum_yy = 0.0;
  int flipped = 0;
  for (int k = 0; k < n; ++k) {
    Measurement m = kTrue;
    ApplyNoise(noise, &m, &rng);
    const double dx = m.x - kTrue.x, dy = m.y - kTrue.y;
    sum_x += dx;
    sum_xx += dx * dx;
    sum_y += dy;
    sum_yy += dy * dy;
    flipped += m.reject != kTrue.reject;
    EXPECT_EQ(m.y_extent, kTrue.y_extent);
  }
  // Tolerances of 5 standard errors: mean sigma/sqrt(n), sd sigma/sqrt(2n), share
  // sqrt(p(1-p)/n).
  EXPECT_NEAR(sum_x / n, 0.0, 5 * 5e-4 / std::sqrt(n));
  EXPECT_NEAR(sum_y / n, 0.0, 5 * 5e-4 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_xx / n), 5e-4, 5 * 5e-4 / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(sum_yy / n), 5e-4, 5 * 5e-4 / std::sqrt(2.0 * n));
  EXPECT_NEAR(static_cast<double>(flipped) / n, 0.1, 5 * std::sqrt(0.09 / n));
}

TEST(DetectionNoise, ValidationNamesTheField) {
  EXPECT_TRUE(ValidateDetectionNoise(DetectionNoise{}).ok());
  EXPECT_EQ(ValidateDetectionNoise({-1e-3, 0.0, 1}).message, "sorting.detection_noise.position_sigma: must be >= 0");
  EXPECT_EQ(ValidateDetectionNoise({0.0, 1.5, 1}).message,
            "sorting.detection_noise.misclassification_rate: must be in [0, 1]");
}

TEST(UnitUniform, StaysInTheHalfOpenUnitInterval) {
  std::mt19937_64 rng(1);
  double lo = 1.0, hi = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double u = UnitUniform(&rng);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_LT(lo, 1e-3);  // 10000 draws reach both ends
  EXPECT_GT(hi, 1.0 - 1e-3);
}

}  // namespace
}  // namespace sorter::engine::sorting
