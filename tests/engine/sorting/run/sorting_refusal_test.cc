// The sorting run's own refusals (the service validates first; these are the engine's
// last line of defence): each names the field and the allowed range or minimum.
#include <gtest/gtest.h>

#include "engine/sorting/run/sorting_run.h"
#include "engine/sorting/run/sorting_setup.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

SortingRunConfig Valid() {
  SortingRunConfig c = testing::TestSortingConfig(1.1);
  c.arrangement_source = ArrangementSource::kExplicit;
  return c;
}

void ExpectRefused(const SortingRunConfig& c, const std::string& piece) {
  const EngineError e = ValidateSortingRun(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig) << e.message;
  EXPECT_NE(e.message.find(piece), std::string::npos) << e.message;
}

TEST(SortingRefusal, TheDefaultIsValid) { EXPECT_TRUE(ValidateSortingRun(Valid()).ok()); }

TEST(SortingRefusal, NozzleBarOutsideTheDomain) {
  SortingRunConfig c = Valid();
  c.arrangement.nozzle.x = -0.1;
  ExpectRefused(c, "sorting.arrangement.nozzle.x: -0.1 m puts the nozzle bar outside the domain");
  c = Valid();
  c.arrangement.nozzle.z = 0.01;
  ExpectRefused(c, "sorting.arrangement.nozzle.z");
}

TEST(SortingRefusal, ContainerThatIntersectsTheBelt) {
  SortingRunConfig c = Valid();
  c.arrangement.reject.x = -0.05;
  c.arrangement.reject.z = -0.005;
  ExpectRefused(c, "intersects the belt");
  c = Valid();
  c.arrangement.accept_x = -0.1;
  c.arrangement.accept.z = -0.005;
  c.arrangement.nozzle.z = -0.002;  // stays above the accept opening, so the container is what fails
  ExpectRefused(c, "sorting.arrangement.accept: the accept container");
}

TEST(SortingRefusal, FrameRateTooLowNamesTheMinimum) {
  SortingRunConfig c = Valid();
  c.model = SortingModelKind::kTracking;
  c.detection.frame_rate = 10.0;
  // v_max = 1.5 * 1.1 + 0.5 = 2.15 m/s; 2 * 2.15 / 0.1 = 43 Hz.
  ExpectRefused(c, "at least 43 Hz");
}

TEST(SortingRefusal, NothingToSort) {
  SortingRunConfig c = Valid();
  c.mass_flow = 0.0;
  ExpectRefused(c, "nothing would be sorted");
}

}  // namespace
}  // namespace sorter::engine::sorting
