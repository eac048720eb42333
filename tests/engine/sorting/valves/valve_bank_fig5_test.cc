// Seed Fig. 5: (a) an instantaneous valve is open exactly during the command, (b) a lagged
// valve commanded L_open early is at full strength exactly on time and ramps linearly,
// (c) a window too soon after the previous one starts at prev_end + L_close + L_open,
// (d) one that cannot reach full strength before its end is blocked.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

TEST(ValveBankFig5, A_InstantaneousWindowIsExactlyTheCommand) {
  ValveBank bank = MakeBank(ValveMode::kInstantaneous);
  ASSERT_TRUE(bank.Command(3, 42, 0.100, 0.110, 0.05).ok());
  EXPECT_EQ(bank.OpeningFraction(3, 0.100), 1.0);
  EXPECT_EQ(bank.OpeningFraction(3, 0.105), 1.0);
  EXPECT_EQ(bank.OpeningFraction(3, 0.110), 1.0);
  EXPECT_EQ(bank.OpeningFraction(3, std::nextafter(0.100, 0.0)), 0.0);
  EXPECT_EQ(bank.OpeningFraction(3, std::nextafter(0.110, 1.0)), 0.0);
  EXPECT_EQ(bank.OpeningFraction(2, 0.105), 0.0);  // other nozzles stay shut
  ASSERT_EQ(bank.log().size(), 1u);
  const ValveCommand& c = bank.log()[0];
  EXPECT_EQ(c.nozzle, 3);
  EXPECT_EQ(c.particle, 42u);
  EXPECT_EQ(c.effective_start, 0.100);
  EXPECT_EQ(c.effective_end, 0.110);
  EXPECT_FALSE(c.narrowed || c.blocked || c.merged);
  EXPECT_EQ(c.issued_at, 0.05);
}

TEST(ValveBankFig5, B_LaggedUnobstructedWindowIsOnTimeAndRampsLinearly) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  const ValveCommand& c = bank.log()[0];
  EXPECT_EQ(c.effective_start, 0.100);
  EXPECT_EQ(c.effective_end, 0.110);
  EXPECT_FALSE(c.narrowed || c.blocked || c.merged);
  // Opening ramp over [start - 5 ms, start], closing ramp over [end, end + 5 ms].
  EXPECT_EQ(bank.OpeningFraction(0, 0.094), 0.0);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.095), 0.0, kTimeTol);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.0975), 0.5, kTimeTol);   // start - L_open / 2
  EXPECT_NEAR(bank.OpeningFraction(0, 0.09875), 0.75, kTimeTol);
  EXPECT_EQ(bank.OpeningFraction(0, 0.100), 1.0);
  EXPECT_EQ(bank.OpeningFraction(0, 0.110), 1.0);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.111), 0.8, kTimeTol);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.1125), 0.5, kTimeTol);   // end + L_close / 2
  EXPECT_NEAR(bank.OpeningFraction(0, 0.115), 0.0, kTimeTol);
  EXPECT_EQ(bank.OpeningFraction(0, 0.116), 0.0);
  // Full-strength time only; the ramps are not open time.
  EXPECT_NEAR(bank.counters().open_time[0], 0.010, kTimeTol);
}

TEST(ValveBankFig5, B_UnequalLagsRampOverTheirOwnLengths) {
  ValveBank bank = MakeBank(ValveMode::kLagged, 32, 0.002, 0.008);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.0).ok());
  EXPECT_NEAR(bank.OpeningFraction(0, 0.099), 0.5, kTimeTol);
  EXPECT_NEAR(bank.OpeningFraction(0, 0.114), 0.5, kTimeTol);
  // The gap to the next window is L_close + L_open = 10 ms whichever lag is longer.
  ASSERT_TRUE(bank.Command(0, 2, 0.112, 0.130, 0.0).ok());
  EXPECT_NEAR(bank.log()[1].effective_start, 0.120, kTimeTol);
}

TEST(ValveBankFig5, C_WindowTooSoonAfterThePreviousIsNarrowed) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(5, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(5, 2, 0.115, 0.130, 0.0).ok());
  const ValveCommand& c = bank.log()[1];
  EXPECT_EQ(c.effective_start, 0.110 + 0.010);  // prev_end + L_close + L_open, exactly
  EXPECT_EQ(c.effective_end, 0.130);
  EXPECT_TRUE(c.narrowed);
  EXPECT_FALSE(c.blocked || c.merged);
  // The valve closes fully, then reopens: zero at the junction of the two ramps.
  EXPECT_NEAR(bank.OpeningFraction(5, 0.1125), 0.5, kTimeTol);
  EXPECT_NEAR(bank.OpeningFraction(5, 0.115), 0.0, kTimeTol);
  EXPECT_NEAR(bank.OpeningFraction(5, 0.1175), 0.5, kTimeTol);
  EXPECT_EQ(bank.OpeningFraction(5, 0.120), 1.0);
  EXPECT_EQ(bank.counters().narrowed, 1);
  EXPECT_EQ(bank.counters().openings, 2);
  EXPECT_NEAR(bank.counters().open_time[5], 0.010 + 0.010, kTimeTol);
}

TEST(ValveBankFig5, D_WindowThatCannotReachFullStrengthIsBlocked) {
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(5, 1, 0.100, 0.110, 0.0).ok());
  ASSERT_TRUE(bank.Command(5, 2, 0.112, 0.118, 0.0).ok());
  const ValveCommand& c = bank.log()[1];
  EXPECT_TRUE(c.blocked);
  EXPECT_FALSE(c.narrowed || c.merged);
  EXPECT_TRUE(std::isnan(c.effective_start));
  EXPECT_TRUE(std::isnan(c.effective_end));
  EXPECT_EQ(bank.Windows(5).size(), 1u);  // nothing scheduled
  EXPECT_EQ(bank.OpeningFraction(5, 0.116), 0.0);
  EXPECT_EQ(bank.counters().blocked, 1);
  EXPECT_EQ(bank.counters().activations, 1);
  // Ending exactly at prev_end + 10 ms leaves a zero-length pulse: narrowed, not blocked
  // (written as the sum the bank computes, so the two ends are the same double).
  ASSERT_TRUE(bank.Command(5, 3, 0.112, 0.110 + 0.010, 0.0).ok());
  EXPECT_FALSE(bank.log()[2].blocked);
  EXPECT_TRUE(bank.log()[2].narrowed);
  EXPECT_EQ(bank.log()[2].effective_start, bank.log()[2].effective_end);
}

}  // namespace
}  // namespace sorter::engine::sorting
