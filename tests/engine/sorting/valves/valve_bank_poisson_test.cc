// Lagged valves under a sparse random stream of commands: the share of narrowed against
// blocked commands that the rules of valve_bank.h imply, with narrow/block (the default,
// PHYSICS.md §5) and with the merge option.
//
// Set-up: one nozzle, requests [r, r + Δt] of fixed length Δt at the times r of a Poisson
// process of rate λ, each issued well ahead (issued_at = r - 20 ms, so rule 1 never cuts),
// lagged with gap G = L_close + L_open > Δt. Commands come in start order, so there is never
// a "next" window and rule 3's cut min(e, next_start - gap) never applies. Every window
// that is scheduled (plain or narrowed) ends at its request's end r + Δt, so only the time
// u since the start r_p of the last scheduled request decides the fate of the next one.
//
// Narrow/block: a = max(r, r_p + Δt + G), b = r + Δt, so with u = r - r_p
//   blocked  for u in [0, G)          (a > b),
//   narrowed for u in [G, G + Δt)     (u = G gives a zero-length, narrowed pulse),
//   plain    for u >= G + Δt.
// A blocked command schedules nothing, so r_p stays. By memorylessness, after a scheduled
// request the stream starts afresh: the commands in the next G are blocked (Poisson, mean
// λG), and the first one after that is narrowed with probability 1 - exp(-λΔt). Expected
// narrowed : blocked = (1 - exp(-λΔt)) : λG, which tends to Δt : G as λ(G + Δt) -> 0.
//
// Merge: the scheduled window is [r_p, r_p + Δt] (extended by merges to the last merged
// request's end). With u measured from the last request that scheduled or extended it:
//   merged   for u in [0, Δt]         (overlaps or touches: start <= e and s <= end),
//   blocked  for u in (Δt, G)         (a = r_p + Δt + G > r + Δt),
//   narrowed for u in [G, G + Δt),
// each merge restarting the clock. Per restart: blocked mean exp(-λΔt) λ(G - Δt),
// narrowed exp(-λΔt) (1 - exp(-λΔt)); expected narrowed : blocked =
// (1 - exp(-λΔt)) : λ(G - Δt) -> Δt : (G - Δt).
//
// The code's rules agree with the brief's derivation (blocked for s in [0, G) resp.
// [Δt, G), narrowed for [G, G + Δt)); the exact finite-λ ratios above are what is checked,
// the limits differ from them by less than 1 % at λ(G + Δt) = 0.06.
//
// Tolerance: with n = narrowed + blocked, the narrowed share f = n_narrowed / n is
// binomial given n (narrowed and blocked commands are thinnings of one Poisson stream,
// nearly independent when pairs dominate), so |f - p| <= 4 sqrt(p (1 - p) / n) with p the
// expected share; 400 000 commands give n = 22 863 (narrow) and 19 115 (merge), tolerances
// of 0.0098 and 0.0116 on expected shares of 0.1660 and 0.1992 (measured 0.1639 and
// 0.1974): the two modes' shares are 0.033 apart, about three tolerances, so the check also
// tells the modes apart.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <cstdio>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kLag = 0.005;         // s, L_open = L_close (seed)
constexpr double kGap = 2.0 * kLag;    // s, G
constexpr double kDuration = 0.002;    // s, Δt < G
constexpr double kRate = 5.0;          // 1/s, λ: λ(G + Δt) = 0.06, pairs dominate
constexpr int kCommands = 400000;

struct Shares {
  long long narrowed = 0;
  long long blocked = 0;
  long long merged = 0;
};

Shares RunPoissonStream(LaggedOverlap overlap) {
  ValveBank bank = MakeBank(ValveMode::kLagged, 1, kLag, kLag, overlap);
  std::mt19937_64 rng(20261225);
  std::exponential_distribution<double> wait(kRate);
  double r = 0.1;
  for (int k = 0; k < kCommands; ++k) {
    r += wait(rng);
    const EngineError e = bank.Command(0, static_cast<uint32_t>(k), r, r + kDuration, r - 0.020);
    EXPECT_TRUE(e.ok()) << e.message;
    bank.Forget(r - 0.020);
  }
  Shares s;
  s.narrowed = bank.counters().narrowed;
  s.blocked = bank.counters().blocked;
  s.merged = bank.counters().merged;
  return s;
}

void ExpectNarrowedShare(const Shares& s, double expected_ratio, const char* mode) {
  const double n = static_cast<double>(s.narrowed + s.blocked);
  ASSERT_GT(n, 1000.0);
  const double p = expected_ratio / (1.0 + expected_ratio);
  const double f = static_cast<double>(s.narrowed) / n;
  const double tolerance = 4.0 * std::sqrt(p * (1.0 - p) / n);
  EXPECT_NEAR(f, p, tolerance) << mode << ": narrowed " << s.narrowed << ", blocked " << s.blocked << ", merged "
                               << s.merged << "; narrowed : blocked " << static_cast<double>(s.narrowed) / s.blocked
                               << ", expected " << expected_ratio;
  std::printf("%s: narrowed %lld, blocked %lld, merged %lld; narrowed share %.4f, expected %.4f +- %.4f\n", mode,
              s.narrowed, s.blocked, s.merged, f, p, tolerance);
}

TEST(ValveBankPoisson, NarrowBlockGivesNarrowedToBlockedOfDurationToGap) {
  const Shares s = RunPoissonStream(LaggedOverlap::kNarrow);
  EXPECT_EQ(s.merged, 0);
  const double expected = -std::expm1(-kRate * kDuration) / (kRate * kGap);  // -> Δt / G = 0.2
  ExpectNarrowedShare(s, expected, "narrow");
}

TEST(ValveBankPoisson, MergeGivesNarrowedToBlockedOfDurationToGapLessDuration) {
  const Shares s = RunPoissonStream(LaggedOverlap::kMerge);
  EXPECT_GT(s.merged, 0);
  const double expected = -std::expm1(-kRate * kDuration) / (kRate * (kGap - kDuration));  // -> Δt / (G - Δt) = 0.25
  ExpectNarrowedShare(s, expected, "merge");
  // Merges: per restart with probability 1 - exp(-λΔt), i.e. about λΔt of the commands.
  EXPECT_NEAR(static_cast<double>(s.merged) / kCommands, -std::expm1(-kRate * kDuration), 0.002);
}

}  // namespace
}  // namespace sorter::engine::sorting
