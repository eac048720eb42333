// Forget(t) drops finished windows without changing any answer for times >= t: a long
// controller-like run with and without Forget gives identical fractions and an identical
// log, while the retained windows per nozzle stay few (what keeps lookups O(1)).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

void RunWithAndWithoutForget(ValveMode mode, LaggedOverlap overlap = LaggedOverlap::kMerge) {
  ValveBank forgetting = MakeBank(mode, 32, 0.005, 0.005, overlap);
  ValveBank keeping = MakeBank(mode, 32, 0.005, 0.005, overlap);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double dt = 1e-4;
  size_t most_retained = 0;
  for (int step = 0; step < 20000; ++step) {
    const double t = step * dt;
    // About 60 commands per second per nozzle, due 5-50 ms ahead (so some arrive out of
    // start order), 2-10 ms long: enough to narrow, block and merge now and then.
    if (u(rng) < 0.2) {
      const int nozzle = static_cast<int>(u(rng) * 32.0);
      const double start = t + 0.005 + 0.045 * u(rng);
      const double end = start + 0.002 + 0.008 * u(rng);
      const uint32_t particle = static_cast<uint32_t>(step);
      ASSERT_TRUE(forgetting.Command(nozzle, particle, start, end, t).ok());
      ASSERT_TRUE(keeping.Command(nozzle, particle, start, end, t).ok());
    }
    forgetting.Forget(t);
    for (int n = 0; n < 32; ++n) {
      ASSERT_EQ(forgetting.OpeningFraction(n, t), keeping.OpeningFraction(n, t)) << "nozzle " << n << " t " << t;
      most_retained = std::max(most_retained, forgetting.Windows(n).size());
    }
  }
  ASSERT_EQ(forgetting.log().size(), keeping.log().size());
  for (size_t i = 0; i < keeping.log().size(); ++i) {
    const ValveCommand& a = forgetting.log()[i];
    const ValveCommand& b = keeping.log()[i];
    EXPECT_EQ(a.blocked, b.blocked) << i;
    EXPECT_EQ(a.narrowed, b.narrowed) << i;
    EXPECT_EQ(a.merged, b.merged) << i;
    if (!a.blocked) {
      EXPECT_EQ(a.effective_start, b.effective_start) << i;
      EXPECT_EQ(a.effective_end, b.effective_end) << i;
    }
  }
  EXPECT_EQ(forgetting.counters().open_time, keeping.counters().open_time);
  // The mix exercises every rule (not a vacuous comparison).
  const bool merges = mode == ValveMode::kInstantaneous || overlap == LaggedOverlap::kMerge;
  if (merges) EXPECT_GT(keeping.counters().merged, 0);
  else EXPECT_EQ(keeping.counters().merged, 0);
  if (mode == ValveMode::kLagged) {
    EXPECT_GT(keeping.counters().narrowed, 0);
    EXPECT_GT(keeping.counters().blocked, 0);
  }
  // Only the windows due within the next ~60 ms survive a Forget.
  EXPECT_LE(most_retained, 12u);
  EXPECT_GT(keeping.Windows(0).size(), 50u);
}

TEST(ValveBankForget, LaggedAnswersAreUnchangedForTimesAfterTheHorizon) {
  RunWithAndWithoutForget(ValveMode::kLagged, LaggedOverlap::kNarrow);
}

TEST(ValveBankForget, LaggedMergingAnswersAreUnchangedForTimesAfterTheHorizon) {
  RunWithAndWithoutForget(ValveMode::kLagged, LaggedOverlap::kMerge);
}

TEST(ValveBankForget, InstantaneousAnswersAreUnchangedForTimesAfterTheHorizon) {
  RunWithAndWithoutForget(ValveMode::kInstantaneous);
}

TEST(ValveBankForget, KeepsAWindowUntilItsClosingRampHasEnded) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  bank.Forget(0.113);
  ASSERT_EQ(bank.Windows(0).size(), 1u);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.113), 0.4, kTimeTol);
  bank.Forget(0.116);
  EXPECT_EQ(bank.Windows(0).size(), 0u);
  EXPECT_EQ(bank.OpeningFraction(0, 0.116), 0.0);
}

TEST(ValveBankForget, ADroppedWindowStillKeepsItsGap) {
  // A caller that forgets ahead of its commands (issued before the horizon) still gets
  // the gap to the dropped window.
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  bank.Forget(0.116);
  ASSERT_TRUE(bank.Command(0, 2, 0.112, 0.130, 0.0).ok());
  EXPECT_TRUE(bank.log()[1].narrowed);
  EXPECT_FALSE(bank.log()[1].merged);
  EXPECT_EQ(bank.log()[1].effective_start, 0.110 + 0.010);
}

}  // namespace
}  // namespace sorter::engine::sorting
