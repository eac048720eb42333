// Four lanes of doubles for the point-sphere kernels (GCC vector extensions: two SSE2
// registers on the x86-64 baseline, one AVX register where the compiler may use it). Each
// lane does the IEEE operations a scalar expression would, in the same order (no FMA: the
// project's -ffp-contract=off), so the bits depend neither on the lane nor on the CPU.
//
// Only inlined helpers take or return these types: no ABI question, hence -Wpsabi off for
// every file that includes this one (the only ones that use them).
#pragma once

#pragma GCC diagnostic ignored "-Wpsabi"

#include <cmath>
#include <cstring>

namespace sorter::engine::dem::lanes {

typedef double V4 __attribute__((vector_size(32)));
typedef long long M4 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline V4 Load(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void Store(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }

// mask ? a : b, lane by lane.
[[gnu::always_inline]] inline V4 Select(M4 mask, V4 a, V4 b) { return (V4)(((M4)a & mask) | ((M4)b & ~mask)); }

[[gnu::always_inline]] inline bool Any(M4 mask) { return (mask[0] | mask[1] | mask[2] | mask[3]) != 0; }

// The rows of the 4 x 4 matrix whose columns are a, b, c, d: rows[l] = {a[l], b[l], c[l], d[l]}.
[[gnu::always_inline]] inline void Transpose(V4 a, V4 b, V4 c, V4 d, V4 rows[4]) {
  // (__builtin_shufflevector: GCC from 12 and clang alike.)
  const V4 ab_even = __builtin_shufflevector(a, b, 0, 4, 2, 6), ab_odd = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  const V4 cd_even = __builtin_shufflevector(c, d, 0, 4, 2, 6), cd_odd = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  rows[0] = __builtin_shufflevector(ab_even, cd_even, 0, 1, 4, 5);
  rows[1] = __builtin_shufflevector(ab_odd, cd_odd, 0, 1, 4, 5);
  rows[2] = __builtin_shufflevector(ab_even, cd_even, 2, 3, 6, 7);
  rows[3] = __builtin_shufflevector(ab_odd, cd_odd, 2, 3, 6, 7);
}

// |x|, lane by lane (the sign bit cleared).
[[gnu::always_inline]] inline V4 Abs(V4 x) {
  const M4 magnitude = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return (V4)((M4)x & magnitude);
}

// Two lanes: one SSE2 register on the x86-64 baseline, where comparisons and selects of
// the four-lane type would be split into scalar code. For code built for the baseline only.
typedef double V2 __attribute__((vector_size(16)));
typedef long long M2 __attribute__((vector_size(16)));

[[gnu::always_inline]] inline V2 Load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void Store2(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline V2 Select2(M2 mask, V2 a, V2 b) { return (V2)(((M2)a & mask) | ((M2)b & ~mask)); }
[[gnu::always_inline]] inline bool Any2(M2 mask) { return (mask[0] | mask[1]) != 0; }
[[gnu::always_inline]] inline V2 Abs2(V2 x) {
  const M2 magnitude = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return (V2)((M2)x & magnitude);
}

// Correctly rounded square roots (IEEE), lane by lane; the packed instruction where there is one.
[[gnu::always_inline]] inline V4 Sqrt(V4 x) {
#if defined(__AVX__)
  return __builtin_ia32_sqrtpd256(x);
#elif defined(__SSE2__)
  typedef double V2 __attribute__((vector_size(16)));
  const V2 lo = __builtin_ia32_sqrtpd(V2{x[0], x[1]}), hi = __builtin_ia32_sqrtpd(V2{x[2], x[3]});
  return V4{lo[0], lo[1], hi[0], hi[1]};
#else
  return V4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// The lane policy of the contact law (engine/dem/contact/linear_coulomb_law.h): four
// contacts at once, the same operations per lane as ScalarLanes.
struct V4Lanes {
  using T = V4;
  using M = M4;
  // (A comparison of V4s gives a vector of long, the same bits as M4.)
  template <class Mask>
  [[gnu::always_inline]] static T Select(Mask mask, T a, T b) { return lanes::Select((M)mask, a, b); }
  template <class Mask>
  [[gnu::always_inline]] static bool Any(Mask mask) { return lanes::Any((M)mask); }
  [[gnu::always_inline]] static T Sqrt(T x) { return lanes::Sqrt(x); }
};

}  // namespace sorter::engine::dem::lanes
