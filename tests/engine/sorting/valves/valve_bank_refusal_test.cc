// Invalid configurations and commands come back as InvalidConfig naming the field; a
// refused command is not logged and changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/sorting/valves/valve_bank.h"
#include "valve_bank_test_util.h"

namespace sorter::engine::sorting {
namespace {

void ExpectInvalid(const EngineError& e, const std::string& field) {
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig) << e.message;
  EXPECT_NE(e.message.find(field + ":"), std::string::npos) << e.message;
}

TEST(ValveBankRefusal, InvalidConfigurationsNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ValveBank bank;
  ValveBankConfig c = DefaultValveBankConfig();
  EXPECT_TRUE(ValveBank::Build(c, &bank).ok());
  EXPECT_EQ(bank.nozzle_count(), 32);
  c.nozzle_count = 0;
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.nozzle_count");
  c = DefaultValveBankConfig();
  c.open_lag = -1e-3;
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.open_lag");
  c.open_lag = inf;
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.open_lag");
  c = DefaultValveBankConfig();
  c.close_lag = nan;
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.close_lag");
  c.close_lag = -1e-9;
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.close_lag");
  c = DefaultValveBankConfig();
  c.mode = static_cast<ValveMode>(7);
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.mode");
  c = DefaultValveBankConfig();
  EXPECT_EQ(c.lagged_overlap, LaggedOverlap::kNarrow);  // PHYSICS.md §5 by default
  c.lagged_overlap = static_cast<LaggedOverlap>(5);
  ExpectInvalid(ValveBank::Build(c, &bank), "valves.lagged_overlap");
  // Zero lags are allowed: a lagged bank with no lag behaves like an instantaneous one
  // except that touching windows stay separate.
  c = DefaultValveBankConfig();
  c.mode = ValveMode::kLagged;
  c.open_lag = c.close_lag = 0.0;
  EXPECT_TRUE(ValveBank::Build(c, &bank).ok());
}

TEST(ValveBankRefusal, InvalidCommandsNameTheFieldAndLeaveNoTrace) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ValveBank bank = MakeBank(ValveMode::kLagged);
  ASSERT_TRUE(bank.Command(0, 1, 0.100, 0.110, 0.05).ok());
  ExpectInvalid(bank.Command(-1, 2, 0.2, 0.3, 0.05), "valve_command.nozzle");
  ExpectInvalid(bank.Command(32, 2, 0.2, 0.3, 0.05), "valve_command.nozzle");
  ExpectInvalid(bank.Command(0, 2, nan, 0.3, 0.05), "valve_command.requested_start");
  ExpectInvalid(bank.Command(0, 2, 0.2, inf, 0.05), "valve_command.requested_end");
  ExpectInvalid(bank.Command(0, 2, 0.2, 0.3, nan), "valve_command.issued_at");
  ExpectInvalid(bank.Command(0, 2, 0.3, 0.2, 0.05), "valve_command.requested_end");
  ExpectInvalid(bank.Command(0, 2, 0.2, 0.3, 0.04), "valve_command.issued_at");  // earlier than the last
  EXPECT_EQ(bank.log().size(), 1u);
  EXPECT_EQ(bank.counters().commands, 1);
  EXPECT_EQ(bank.Windows(0).size(), 1u);
  EXPECT_NEAR(bank.counters().TotalOpenTime(), 0.010, kTimeTol);
  EXPECT_TRUE(bank.Command(0, 2, 0.2, 0.3, 0.05).ok());  // the same issue time is fine
}

}  // namespace
}  // namespace sorter::engine::sorting
