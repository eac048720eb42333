// Merging (our rule 2 in valve_bank.h; always in instantaneous mode, in lagged mode only
// with the lagged_overlap = kMerge option): a command that overlaps or touches a window
// still open extends it instead of closing and reopening the valve; its effective window is the
// request clipped to the fused window; extensions stop at a neighbour's gap; a command can
// bridge two windows; open time counts the fused window once.
#include <gtest/gtest.h>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

TEST(ValveBankMerge, InstantaneousOverlappingTouchingAndInsideWindowsFuse) {
  ValveBank bank = MakeBank(ValveMode::kInstantaneous);
  ASSERT_TRUE(bank.Command(0, 1, 0.10, 0.20, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.15, 0.30, 0.0).ok());  // overlaps
  ASSERT_TRUE(bank.Command(0, 3, 0.30, 0.35, 0.0).ok());  // touches the end
  ASSERT_TRUE(bank.Command(0, 4, 0.12, 0.13, 0.0).ok());  // inside: adds nothing
  ASSERT_EQ(bank.Windows(0).size(), 1u);
  EXPECT_EQ(bank.Windows(0)[0].start, 0.10);
  EXPECT_EQ(bank.Windows(0)[0].end, 0.35);
  for (size_t k = 1; k < 4; ++k) {
    EXPECT_TRUE(bank.log()[k].merged) << k;
    EXPECT_FALSE(bank.log()[k].narrowed || bank.log()[k].blocked) << k;
    EXPECT_EQ(bank.log()[k].effective_start, bank.log()[k].requested_start) << k;
    EXPECT_EQ(bank.log()[k].effective_end, bank.log()[k].requested_end) << k;
  }
  EXPECT_FALSE(bank.log()[0].merged);
  EXPECT_EQ(bank.counters().merged, 3);
  EXPECT_EQ(bank.counters().activations, 4);
  EXPECT_EQ(bank.counters().openings, 1);
  EXPECT_NEAR(bank.counters().open_time[0], 0.25, kTimeTol);  // once, not 0.1+0.15+0.05+0.01
  EXPECT_EQ(bank.OpeningFraction(0, 0.25), 1.0);
  EXPECT_EQ(bank.OpeningFraction(0, 0.30), 1.0);
}

TEST(ValveBankMerge, LaggedOverlapStaysAtFullStrengthWithoutAClosingRamp) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.105, 0.120, 0.0).ok());
  EXPECT_TRUE(bank.log()[1].merged);
  EXPECT_FALSE(bank.log()[1].narrowed);
  EXPECT_EQ(bank.OpeningFraction(0, 0.112), 1.0);  // would be 0.6 on the old closing ramp
  EXPECT_NEAR(bank.OpeningFraction(0, 0.1225), 0.5, kTimeTol);
  EXPECT_NEAR(bank.counters().open_time[0], 0.020, kTimeTol);
  // Touching the start: the start moves earlier, with a new opening ramp before it.
  ASSERT_TRUE(bank.Command(0, 3, 0.090, 0.100, 0.0).ok());
  EXPECT_TRUE(bank.log()[2].merged);
  EXPECT_EQ(bank.Windows(0)[0].start, 0.090);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.0875), 0.5, kTimeTol);
  EXPECT_NEAR(bank.counters().open_time[0], 0.030, kTimeTol);
}

TEST(ValveBankMerge, ExtensionStopsAtTheNextWindowsGap) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.130, 0.140, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 3, 0.105, 0.125, 0.0).ok());  // touches the first only
  const ValveCommand& c = bank.log()[2];
  EXPECT_TRUE(c.merged);
  EXPECT_TRUE(c.narrowed);
  EXPECT_EQ(c.effective_start, 0.105);
  EXPECT_EQ(c.effective_end, 0.130 - 0.010);  // next start - (L_close + L_open)
  ASSERT_EQ(bank.Windows(0).size(), 2u);
  EXPECT_EQ(bank.Windows(0)[0].end, 0.130 - 0.010);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.125), 0.0, kTimeTol);  // closed between the two
}

TEST(ValveBankMerge, ExtensionStopsAtThePreviousWindowsGap) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.130, 0.140, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 3, 0.115, 0.135, 0.0).ok());  // touches the second only
  const ValveCommand& c = bank.log()[2];
  EXPECT_TRUE(c.merged);
  EXPECT_TRUE(c.narrowed);
  EXPECT_EQ(c.effective_start, 0.110 + 0.010);
  EXPECT_EQ(c.effective_end, 0.135);
  EXPECT_EQ(bank.Windows(0)[1].start, 0.110 + 0.010);
  EXPECT_EQ(bank.Windows(0)[1].end, 0.140);
}

TEST(ValveBankMerge, ACommandSpanningTwoWindowsBridgesThem) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.130, 0.140, 0.0).ok());
  EXPECT_EQ(bank.counters().openings, 2);
  ASSERT_TRUE(bank.Command(0, 3, 0.105, 0.135, 0.0).ok());
  EXPECT_TRUE(bank.log()[2].merged);
  EXPECT_FALSE(bank.log()[2].narrowed);
  ASSERT_EQ(bank.Windows(0).size(), 1u);
  EXPECT_EQ(bank.Windows(0)[0].start, 0.100);
  EXPECT_EQ(bank.Windows(0)[0].end, 0.140);
  EXPECT_EQ(bank.OpeningFraction(0, 0.120), 1.0);
  EXPECT_EQ(bank.counters().openings, 1);
  EXPECT_NEAR(bank.counters().open_time[0], 0.040, kTimeTol);
}

TEST(ValveBankMerge, ANozzlesWindowsNeverMergeWithAnotherNozzles) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(1, 1, 0.105, 0.115, 0.0).ok());
  EXPECT_FALSE(bank.log()[1].merged || bank.log()[1].narrowed);
  EXPECT_NEAR(bank.counters().TotalOpenTime(), 0.020, kTimeTol);
}

// The lagged default (PHYSICS.md §5) never merges: an overlapping request like the one in
// LaggedOverlapStaysAtFullStrengthWithoutAClosingRamp is blocked when it ends before
// 0.110 + 10 ms (where it would have to start), one that reaches beyond that is narrowed.
TEST(ValveBankMerge, LaggedDefaultNarrowsOrBlocksInsteadOfMerging) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.105, 0.118, 0.0).ok());
  EXPECT_TRUE(bank.log()[1].blocked);
  EXPECT_FALSE(bank.log()[1].merged);
  ASSERT_TRUE(bank.Command(0, 3, 0.105, 0.125, 0.0).ok());
  const ValveCommand& c = bank.log()[2];
  EXPECT_FALSE(c.merged || c.blocked);
  EXPECT_TRUE(c.narrowed);
  EXPECT_NEAR(c.effective_start, 0.120, kTimeTol);
  EXPECT_EQ(c.effective_end, 0.125);
  ASSERT_EQ(bank.Windows(0).size(), 2u);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.112), 0.6, kTimeTol);  // the first window closes
  EXPECT_EQ(bank.counters().merged, 0);
  EXPECT_EQ(bank.counters().openings, 2);
}

}  // namespace
}  // namespace sorter::engine::sorting
