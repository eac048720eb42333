// Parameter ranges, pair edits and the rank correlation the trend tests rely on.
#include "engine/dem/calibration/parameter_range.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::dem {
namespace {

ParameterRange Friction(double lo, double hi, int points) {
  return {{"SB", "SB", PairField::kSlidingFriction}, lo, hi, points};
}

TEST(ParameterRange, ValuesAreEvenlySpacedAndEndOnHi) {
  const std::vector<double> v = RangeValues(Friction(0.1, 0.5, 5));
  ASSERT_EQ(v.size(), 5u);
  EXPECT_DOUBLE_EQ(v[0], 0.1);
  EXPECT_DOUBLE_EQ(v[2], 0.3);
  EXPECT_DOUBLE_EQ(v[4], 0.5);
  EXPECT_EQ(RangeValues(Friction(0.2, 0.2, 1)), std::vector<double>{0.2});
}

TEST(ParameterRange, AnEmptyRangeIsRefusedByName) {
  EngineError e = ValidateRange(Friction(0.5, 0.1, 3), "calibration.fit");
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(e.message, "calibration.fit (SB, SB).sliding_friction: the range [0.5, 0.1] is empty");
  e = ValidateRange(Friction(0.3, 0.3, 2), "calibration.fit");
  EXPECT_NE(e.message.find("is empty"), std::string::npos) << e.message;
  EXPECT_TRUE(ValidateRange(Friction(0.3, 0.3, 1), "f").ok());
  EXPECT_NE(ValidateRange(Friction(0.1, 0.3, 0), "f").message.find("points"), std::string::npos);
  const ParameterRange cor{{"SB", "SW", PairField::kRestitution}, 0.0, 0.5, 3};
  EXPECT_NE(ValidateRange(cor, "f").message.find("(0, 1]"), std::string::npos);
}

TEST(ParameterRange, SetsOnePairValueAndRefusesAnUnknownPair) {
  MaterialPairTable t = SeedMaterialPairTable();
  ASSERT_TRUE(SetPairParameter({"SW", "SB", PairField::kRollingFriction}, 0.05, &t).ok());
  MaterialPairValues v;
  ASSERT_TRUE(t.Lookup("SB", "SW", &v).ok());
  EXPECT_EQ(v.rolling_friction, 0.05);
  EXPECT_EQ(v.sliding_friction, 0.4);  // Tab. 1, untouched
  EXPECT_EQ(v.restitution, 0.19);
  EXPECT_FALSE(SetPairParameter({"SB", "glass", PairField::kRestitution}, 0.5, &t).ok());
}

TEST(RankCorrelation, MatchesHandComputedValues) {
  EXPECT_DOUBLE_EQ(RankCorrelation({1, 2, 3}, {10, 20, 35}), 1.0);
  EXPECT_DOUBLE_EQ(RankCorrelation({1, 2, 3}, {3, 2, 1}), -1.0);
  // Ranks (1, 2, 3) against (1, 3, 2): 1 - 6 * 2 / (3 * 8) = 0.5.
  EXPECT_DOUBLE_EQ(RankCorrelation({1, 2, 3}, {5, 9, 7}), 0.5);
  EXPECT_DOUBLE_EQ(RankCorrelation({1, 2, 3}, {4, 4, 4}), 0.0);
  // A tie shares its mean rank: (1, 2.5, 2.5) against (1, 2, 3) -> 0.866...
  EXPECT_NEAR(RankCorrelation({1, 2, 2}, {1, 2, 3}), std::sqrt(0.75), 1e-12);
}

}  // namespace
}  // namespace sorter::engine::dem
