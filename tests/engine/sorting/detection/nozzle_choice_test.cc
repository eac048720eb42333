// Nozzle choice on the default bar (32 nozzles of 5 mm, nozzle 0's lower edge at
// y = -0.01 m, so nozzle i spans [-0.01 + 0.005 i, -0.005 + 0.005 i)): exact sets for
// chosen y and extents, at the bar's ends, and for particles wider than three nozzles.
// Values stay clear of nozzle edges except where a binary layout makes edges exact.
#include "engine/sorting/detection/nozzle_choice.h"

#include <gtest/gtest.h>

namespace sorter::engine::sorting {
namespace {

using V = std::vector<int>;
const NozzleBarLayout kBar;

TEST(ChooseNozzles, AllNozzlesTheIntervalOverlaps) {
  EXPECT_EQ(ChooseNozzles(kBar, 0.0725, 0.004), V({16}));          // [0.0705, 0.0745] in nozzle 16
  EXPECT_EQ(ChooseNozzles(kBar, 0.0700, 0.004), V({15, 16}));      // straddles 0.070
  EXPECT_EQ(ChooseNozzles(kBar, 0.0725, 0.008), V({15, 16, 17}));  // [0.0685, 0.0765]
  EXPECT_EQ(ChooseNozzles(kBar, 0.0725, 0.0), V({16}));            // a point still gets one
}

TEST(ChooseNozzles, WiderThanThreeNozzlesKeepsTheNearest) {
  // [0.0575, 0.0875] overlaps nozzles 13..19; the three centred on y are kept.
  EXPECT_EQ(ChooseNozzles(kBar, 0.0725, 0.030), V({15, 16, 17}));
  // [0.061, 0.081] overlaps 14..18; centres 0.0725, 0.0675, 0.0775 are nearest to 0.071.
  EXPECT_EQ(ChooseNozzles(kBar, 0.071, 0.020), V({15, 16, 17}));
  EXPECT_EQ(ChooseNozzles(kBar, 0.071, 0.020, 2), V({15, 16}));
  EXPECT_EQ(ChooseNozzles(kBar, 0.071, 0.020, 5), V({14, 15, 16, 17, 18}));
}

TEST(ChooseNozzles, ClampedToTheBar) {
  EXPECT_EQ(ChooseNozzles(kBar, -0.012, 0.006), V({0}));        // [-0.015, -0.009]
  EXPECT_EQ(ChooseNozzles(kBar, -0.011, 0.004), V({0}));        // centre off the bar, edge on it
  EXPECT_EQ(ChooseNozzles(kBar, 0.149, 0.010), V({30, 31}));    // [0.144, 0.154]
  EXPECT_EQ(ChooseNozzles(kBar, 0.1525, 0.010), V({31}));       // [0.1475, 0.1575]
  EXPECT_EQ(ChooseNozzles(kBar, 0.150, 0.0), V({31}));          // the bar's upper end
}

TEST(ChooseNozzles, NoneWhenTheIntervalMissesTheBar) {
  EXPECT_EQ(ChooseNozzles(kBar, -0.020, 0.004), V({}));
  EXPECT_EQ(ChooseNozzles(kBar, 0.160, 0.010), V({}));
  EXPECT_EQ(ChooseNozzles(kBar, 0.1505, 0.0), V({}));
}

TEST(ChooseNozzles, TouchingAnEdgeIsNoOverlap) {
  const NozzleBarLayout binary{8, 0.25, 0.0};  // edges exactly representable
  EXPECT_EQ(ChooseNozzles(binary, 0.375, 0.25), V({1}));    // exactly [0.25, 0.5]
  EXPECT_EQ(ChooseNozzles(binary, 0.25, 0.0), V({1}));      // a point on an edge: the upper
  EXPECT_EQ(ChooseNozzles(binary, 0.375, 0.5), V({0, 1, 2}));
  EXPECT_EQ(ChooseNozzles(binary, -0.125, 0.25), V({}));    // touches the bar's lower end only
}

TEST(NozzleBarLayout, ValidationNamesTheField) {
  EXPECT_TRUE(ValidateNozzleBarLayout(kBar).ok());
  EXPECT_EQ(ValidateNozzleBarLayout({0, 5e-3, 0.0}).message, "sorting.nozzles.count: must be >= 1");
  EXPECT_EQ(ValidateNozzleBarLayout({32, 0.0, 0.0}).message, "sorting.nozzles.pitch: must be > 0");
  EXPECT_DOUBLE_EQ(NozzleCentre(kBar, 16), 0.0725);
}

}  // namespace
}  // namespace sorter::engine::sorting
