// A track's votes: class by majority (ties to reject), truth id by majority (ties to the
// most recent), y-extent as mean or max.
#include "engine/sorting/detection/track.h"

#include <gtest/gtest.h>

namespace sorter::engine::sorting {
namespace {

Track Start(const Measurement& m) {
  return Track(7, 0.0, m, CvKalmanFilter(Eigen::Vector2d(m.x, m.y), Eigen::Vector2d::Zero(), 1e-4, 1.0));
}

TEST(Track, ClassByMajorityTiesToReject) {
  Track t = Start({1, 0, 0, 0.004, false});
  EXPECT_FALSE(t.Reject());
  t.Record({1, 0, 0, 0.004, true});
  EXPECT_TRUE(t.Reject());  // 1 of 2
  t.Record({1, 0, 0, 0.004, false});
  EXPECT_FALSE(t.Reject());  // 1 of 3
  t.Record({1, 0, 0, 0.004, true});
  t.Record({1, 0, 0, 0.004, true});
  EXPECT_TRUE(t.Reject());  // 3 of 5
}

TEST(Track, TruthByMajorityTiesToTheMostRecent) {
  Track t = Start({5, 0, 0, 0, false});
  t.Record({9, 0, 0, 0, false});
  EXPECT_EQ(t.MajorityTruth(), 9u);  // 1 : 1, 9 seen last
  t.Record({5, 0, 0, 0, false});
  EXPECT_EQ(t.MajorityTruth(), 5u);
  EXPECT_EQ(t.MajorityTruthHits(), 2);
  EXPECT_EQ(t.hits(), 3);
}

TEST(Track, ExtentIsTheMeanOrTheMax) {
  Track t = Start({1, 0, 0, 0.004, false});
  t.Record({1, 0, 0, 0.008, false});
  t.Record({1, 0, 0, 0.006, false});
  EXPECT_DOUBLE_EQ(t.Extent(ExtentRule::kMean), 0.006);
  EXPECT_EQ(t.Extent(ExtentRule::kMax), 0.008);
}

}  // namespace
}  // namespace sorter::engine::sorting
