// Commands in issue order but not in start order (first come, first served against the
// windows before and after), causality (nothing changes before the issue time), the
// counters over a mixed sequence, and the strength between and after windows.
#include <gtest/gtest.h>

#include <vector>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

TEST(ValveBankOrder, AnEarlierWindowCommandedLaterYieldsToTheScheduledOne) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.200, 0.210, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.100, 0.195, 0.001).ok());  // runs into the gap before 0.200
  const ValveCommand& c = bank.log()[1];
  EXPECT_FALSE(c.merged || c.blocked);
  EXPECT_TRUE(c.narrowed);
  EXPECT_EQ(c.effective_start, 0.100);
  EXPECT_EQ(c.effective_end, 0.200 - 0.010);
  ASSERT_EQ(bank.Windows(0).size(), 2u);
  EXPECT_EQ(bank.Windows(0)[0].start, 0.100);  // kept sorted by time
  EXPECT_EQ(bank.Windows(0)[1].start, 0.200);
  // Between the two: both gaps leave no room at all.
  ASSERT_TRUE(bank.Command(0, 3, 0.192, 0.198, 0.002).ok());
  EXPECT_TRUE(bank.log()[2].blocked);
  // The scheduled window was not moved or shortened.
  EXPECT_EQ(bank.Windows(0)[1].start, 0.200);
  EXPECT_EQ(bank.Windows(0)[1].end, 0.210);
}

TEST(ValveBankOrder, AnEarlierWindowTouchingAScheduledOneExtendsItsStart) {
  ValveBank bank = MakeMergingLaggedBank();
  ASSERT_TRUE(bank.Command(0, 1, 0.200, 0.210, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.190, 0.205, 0.001).ok());
  EXPECT_TRUE(bank.log()[1].merged);
  EXPECT_FALSE(bank.log()[1].narrowed);
  EXPECT_EQ(bank.Windows(0)[0].start, 0.190);
  EXPECT_EQ(bank.Windows(0)[0].end, 0.210);
}

TEST(ValveBankOrder, ByDefaultAnEarlierOverlappingWindowIsCutByTheScheduledOnesGap) {
  // Narrow/block: the scheduled window is "next"; the new one must end by 0.200 - 10 ms,
  // which leaves the zero-length pulse [0.190, 0.190] (narrowed, not blocked).
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.200, 0.210, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.190, 0.205, 0.001).ok());
  const ValveCommand& c = bank.log()[1];
  EXPECT_FALSE(c.merged || c.blocked);
  EXPECT_TRUE(c.narrowed);
  EXPECT_EQ(c.effective_start, 0.190);
  EXPECT_NEAR(c.effective_end, 0.190, kTimeTol);
  ASSERT_EQ(bank.Windows(0).size(), 2u);
  EXPECT_EQ(bank.Windows(0)[1].start, 0.200);
  EXPECT_EQ(bank.Windows(0)[1].end, 0.210);
}

TEST(ValveBankOrder, InstantaneousOutOfOrderWindowsAreBothServed) {
  ValveBank bank = MakeBank(ValveMode::kInstantaneous);
  ASSERT_TRUE(bank.Command(7, 1, 0.30, 0.40, 0.0).ok());
  ASSERT_TRUE(bank.Command(7, 2, 0.10, 0.20, 0.0).ok());
  EXPECT_FALSE(bank.log()[1].narrowed || bank.log()[1].merged);
  EXPECT_EQ(bank.OpeningFraction(7, 0.15), 1.0);
  EXPECT_EQ(bank.OpeningFraction(7, 0.25), 0.0);  // between
  EXPECT_EQ(bank.OpeningFraction(7, 0.35), 1.0);
  EXPECT_EQ(bank.OpeningFraction(7, 0.45), 0.0);  // after the last
  EXPECT_EQ(bank.OpeningFraction(7, 0.05), 0.0);  // before the first
}

TEST(ValveBankOrder, AWindowCannotOpenBeforeItsCommandArrives) {
  ValveBank lagged = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(lagged.Command(0, 1, 0.102, 0.120, 0.100).ok());
  EXPECT_TRUE(lagged.log()[0].narrowed);
  EXPECT_EQ(lagged.log()[0].effective_start, 0.100 + 0.005);  // issue time + L_open
  EXPECT_NEAR(lagged.OpeningFraction(0, 0.100), 0.0, kTimeTol);  // the ramp starts at the issue time
  ValveBank instantaneous = MakeBank(ValveMode::kInstantaneous);
  ASSERT_TRUE(instantaneous.Command(0, 1, 0.090, 0.120, 0.100).ok());
  EXPECT_TRUE(instantaneous.log()[0].narrowed);
  EXPECT_EQ(instantaneous.log()[0].effective_start, 0.100);
  // Entirely in the past: blocked.
  ASSERT_TRUE(instantaneous.Command(1, 2, 0.050, 0.060, 0.100).ok());
  EXPECT_TRUE(instantaneous.log()[1].blocked);
}

TEST(ValveBankOrder, AWindowThatStartedClosingIsNotExtendedButFollowedAfterTheGap) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  // Issued at 0.112, when the valve is already closing: no merge, the gap rule applies.
  ASSERT_TRUE(bank.Command(0, 2, 0.108, 0.130, 0.112).ok());
  const ValveCommand& c = bank.log()[1];
  EXPECT_FALSE(c.merged);
  EXPECT_TRUE(c.narrowed);
  EXPECT_EQ(c.effective_start, 0.110 + 0.010);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.111), 0.8, kTimeTol);  // the closing ramp is unchanged
  // Issued at the window's end, the valve has not started closing: merged when merging...
  ValveBank open = MakeMergingLaggedBank();
  ASSERT_TRUE(open.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(open.Command(0, 2, 0.108, 0.130, 0.110).ok());
  EXPECT_TRUE(open.log()[1].merged);
  EXPECT_FALSE(open.log()[1].narrowed);
  // ... and by default narrowed after the gap, as when it was already closing.
  ValveBank narrowing = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(narrowing.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(narrowing.Command(0, 2, 0.108, 0.130, 0.110).ok());
  EXPECT_FALSE(narrowing.log()[1].merged);
  EXPECT_TRUE(narrowing.log()[1].narrowed);
  EXPECT_EQ(narrowing.log()[1].effective_start, 0.110 + 0.010);
}

TEST(ValveBankOrder, CountersOverAMixedSequence) {
  // Merging lagged bank, so that nozzle 1 merges.
  ValveBank bank = MakeBank(ValveMode::kLagged, 4, 0.005, 0.005, LaggedOverlap::kMerge);
  // nozzle 0: plain, narrowed, blocked; nozzle 1: plain, merged; nozzle 3: plain.
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(0, 2, 0.115, 0.130, 0.0).ok());   // narrowed to [0.120, 0.130]
  ASSERT_TRUE(bank.Command(0, 3, 0.132, 0.138, 0.0).ok());   // blocked (needs 0.140)
  ASSERT_TRUE(bank.Command(1, 4, 0.100, 0.120, 0.0).ok());
  ASSERT_TRUE(bank.Command(1, 5, 0.110, 0.150, 0.0).ok());   // merged to [0.100, 0.150]
  ASSERT_TRUE(bank.Command(3, 6, 0.200, 0.204, 0.0).ok());
  const ValveCounters& k = bank.counters();
  EXPECT_EQ(k.commands, 6);
  EXPECT_EQ(k.activations, 5);
  EXPECT_EQ(k.narrowed, 1);
  EXPECT_EQ(k.blocked, 1);
  EXPECT_EQ(k.merged, 1);
  EXPECT_EQ(k.openings, 4);
  ASSERT_EQ(k.open_time.size(), 4u);
  EXPECT_NEAR(k.open_time[0], 0.010 + 0.010, kTimeTol);
  EXPECT_NEAR(k.open_time[1], 0.050, kTimeTol);
  EXPECT_EQ(k.open_time[2], 0.0);
  EXPECT_NEAR(k.open_time[3], 0.004, kTimeTol);
  EXPECT_NEAR(k.TotalOpenTime(), 0.074, kTimeTol);
  ASSERT_EQ(bank.log().size(), 6u);
  for (size_t i = 0; i < bank.log().size(); ++i) EXPECT_EQ(bank.log()[i].particle, i + 1);  // issue order
}

TEST(ValveBankOrder, AnyOpenAndFractionsAgreeWithTheSingleQueries) {
  ValveBank bank = MakeBank(ValveMode::kLagged, 4);
  ASSERT_TRUE(bank.Command(1, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(2, 2, 0.105, 0.120, 0.0).ok());
  std::vector<double> f;
  bank.Fractions(0.1025, &f);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 1.0);
  EXPECT_NEAR(f[2], 0.5, kTimeTol);
  EXPECT_EQ(f[3], 0.0);
  EXPECT_TRUE(bank.AnyOpen(0.1025));
  EXPECT_TRUE(bank.AnyOpen(0.124));   // nozzle 2 still closing
  EXPECT_FALSE(bank.AnyOpen(0.126));  // all closed
  EXPECT_FALSE(bank.AnyOpen(0.090));  // none opening yet
}

}  // namespace
}  // namespace sorter::engine::sorting
