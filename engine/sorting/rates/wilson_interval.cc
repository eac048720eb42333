#include "engine/sorting/rates/wilson_interval.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace sorter::engine::sorting {

ProportionInterval WilsonInterval(long long successes, long long trials, double z) {
  assert(successes >= 0 && successes <= trials && z > 0.0);
  if (trials <= 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // At 0/n the lower bound and at n/n the upper bound are 0 and 1 exactly (centre and half
  // coincide); set them so that rounding cannot leave them a few ulps off or outside [0, 1].
  const double lower = successes == 0 ? 0.0 : std::clamp(centre - half, 0.0, 1.0);
  const double upper = successes == trials ? 1.0 : std::clamp(centre + half, 0.0, 1.0);
  return {lower, upper};
}

}  // namespace sorter::engine::sorting
