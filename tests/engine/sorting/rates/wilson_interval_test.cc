// The Wilson score interval: known values (rounded to 1e-4, and to 1e-6 as evaluated from
// the closed form), an independent solution of the defining quadratic, the exact bounds at
// 0/n and n/n, and NaN for no trials.
#include "engine/sorting/rates/wilson_interval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::sorting {
namespace {

// The interval's bounds are the roots p of (k/n - p)^2 = z^2 p (1 - p) / n, i.e. of
//   (n + z^2) p^2 - (2k + z^2) p + k^2 / n = 0,
// solved here with the numerically stable form of the quadratic formula.
ProportionInterval ByQuadratic(long long k, long long n, double z) {
  const double a = static_cast<double>(n) + z * z;
  const double b = -(2.0 * static_cast<double>(k) + z * z);
  const double c = static_cast<double>(k) * static_cast<double>(k) / static_cast<double>(n);
  const double q = -0.5 * (b - std::sqrt(b * b - 4.0 * a * c));  // b < 0: no cancellation
  const double r1 = q / a, r2 = c / q;
  return {std::min(r1, r2), std::max(r1, r2)};
}

TEST(WilsonInterval, KnownValues) {
  // The values quoted for checking (4 decimals).
  ProportionInterval i = WilsonInterval(8, 10);
  EXPECT_NEAR(i.lower, 0.4902, 1e-4);
  EXPECT_NEAR(i.upper, 0.9433, 1e-4);
  i = WilsonInterval(0, 10);
  EXPECT_EQ(i.lower, 0.0);
  EXPECT_NEAR(i.upper, 0.2775, 1e-4);
  i = WilsonInterval(10, 10);
  EXPECT_NEAR(i.lower, 0.7225, 1e-4);
  EXPECT_EQ(i.upper, 1.0);
  // 6 decimals of the closed form; 1e-6 is the rounding of the reference values.
  i = WilsonInterval(8, 10);
  EXPECT_NEAR(i.lower, 0.490162, 1e-6);
  EXPECT_NEAR(i.upper, 0.943318, 1e-6);
  i = WilsonInterval(50, 100);
  EXPECT_NEAR(i.lower, 0.403832, 1e-6);
  EXPECT_NEAR(i.upper, 0.596168, 1e-6);
  i = WilsonInterval(90, 100);
  EXPECT_NEAR(i.lower, 0.825634, 1e-6);
  EXPECT_NEAR(i.upper, 0.944771, 1e-6);
  i = WilsonInterval(1, 1);
  EXPECT_NEAR(i.lower, 0.206549, 1e-6);
  EXPECT_EQ(i.upper, 1.0);
}

TEST(WilsonInterval, AgreesWithTheRootsOfItsDefiningQuadratic) {
  for (const auto& [k, n] : {std::pair{8LL, 10LL}, {3LL, 7LL}, {50LL, 100LL}, {1LL, 1000LL}, {999LL, 1000LL},
                             {123456LL, 200000LL}}) {
    for (double z : {kWilsonZ95, 1.0, 2.575829303549}) {
      const ProportionInterval w = WilsonInterval(k, n, z);
      const ProportionInterval q = ByQuadratic(k, n, z);
      // Two evaluations of the same roots differ by rounding only.
      EXPECT_NEAR(w.lower, q.lower, 1e-12) << k << "/" << n << " z " << z;
      EXPECT_NEAR(w.upper, q.upper, 1e-12) << k << "/" << n << " z " << z;
    }
  }
}

TEST(WilsonInterval, SymmetricInSuccessesAndFailuresAndInsideTheUnitInterval) {
  for (long long n : {1LL, 2LL, 7LL, 40LL, 1000LL}) {
    for (long long k = 0; k <= n; k += (n > 40 ? 97 : 1)) {
      const ProportionInterval a = WilsonInterval(k, n), b = WilsonInterval(n - k, n);
      EXPECT_NEAR(a.lower, 1.0 - b.upper, 1e-12);
      EXPECT_GE(a.lower, 0.0);
      EXPECT_LE(a.upper, 1.0);
      EXPECT_LE(a.lower, static_cast<double>(k) / n);
      EXPECT_GE(a.upper, static_cast<double>(k) / n);
    }
  }
}

TEST(WilsonInterval, NoTrialsGiveNaN) {
  const ProportionInterval i = WilsonInterval(0, 0);
  EXPECT_TRUE(std::isnan(i.lower));
  EXPECT_TRUE(std::isnan(i.upper));
  EXPECT_TRUE(std::isnan(i.width()));
}

}  // namespace
}  // namespace sorter::engine::sorting
