// The Wilson score interval for a binomial proportion k/n (Wilson 1927): the p for which
// |k/n - p| <= z sqrt(p (1 - p) / n), i.e.
//   centre    = (p̂ + z²/2n) / (1 + z²/n)
//   half-width = z / (1 + z²/n) · sqrt(p̂ (1 - p̂) / n + z²/4n²)
// Unlike the normal (Wald) interval it stays inside [0, 1] and does not collapse to zero
// width at 0/n or n/n, which matters for TNRs near 100 % on short runs.
#pragma once

namespace sorter::engine::sorting {

// Two-sided 95 %: the 0.975 quantile of the standard normal distribution.
inline constexpr double kWilsonZ95 = 1.959963984540054;

struct ProportionInterval {
  double lower = 0.0;
  double upper = 0.0;
  double width() const { return upper - lower; }
};

// REQUIRES: 0 <= successes <= trials, z > 0. Both bounds NaN when trials == 0.
ProportionInterval WilsonInterval(long long successes, long long trials, double z = kWilsonZ95);

}  // namespace sorter::engine::sorting
