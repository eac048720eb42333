// The sorting run's warnings (a feed above optical sorting's operating limit) reach the
// API message in order (worker/sorting_result_convert.cc).
#include <gtest/gtest.h>

#include "worker/sorting_result_convert.h"

namespace sorter::worker {
namespace {

TEST(SortingWarningsConvert, EveryWarningIsCopiedInOrder) {
  engine::sorting::SortingRunResult r;
  EXPECT_EQ(ToSortingResult(r).warnings_size(), 0);
  r.warnings = {"feed: first", "second"};
  const v1::SortingResult out = ToSortingResult(r);
  ASSERT_EQ(out.warnings_size(), 2);
  EXPECT_EQ(out.warnings(0), "feed: first");
  EXPECT_EQ(out.warnings(1), "second");
}

}  // namespace
}  // namespace sorter::worker
