#include "clients/sorterctl/progress_bar.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "clients/sorterctl/text_width.h"

namespace sorter::cli {
namespace {

v1::Progress MakeProgress(double fraction, const std::string& detail, double eta) {
  v1::Progress p;
  p.set_fraction(fraction);
  p.set_detail(detail);
  p.set_eta_seconds(eta);
  return p;
}

TEST(ProgressLine, ZeroPercent) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.0, "queued", -1), 0), "[--------------------]   0.0%  queued  ETA --");
}

TEST(ProgressLine, FiftyPercent) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.5, "brick v=1.30 m/s O.2 gen 12", 3.2), 80),
            "[##########----------]  50.0%  brick v=1.30 m/s O.2 gen 12  ETA 3s");
}

TEST(ProgressLine, HundredPercent) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(1.0, "done", 0), 0), "[####################] 100.0%  done  ETA 0s");
}

TEST(ProgressLine, BarRoundsDownSoOnlyCompleteIsFull) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.999, "", 1), 0), "[###################-]  99.9%  ETA 1s");
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.05, "", 1), 0), "[#-------------------]   5.0%  ETA 1s");
}

TEST(ProgressLine, UnknownEta) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.25, "preparing", -1), 0),
            "[#####---------------]  25.0%  preparing  ETA --");
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.25, "preparing", std::nan("")), 0),
            "[#####---------------]  25.0%  preparing  ETA --");
}

TEST(ProgressLine, OutOfRangeFractionIsClamped) {
  EXPECT_EQ(FormatProgressLine(MakeProgress(1.7, "", 0), 0), "[####################] 100.0%  ETA 0s");
  EXPECT_EQ(FormatProgressLine(MakeProgress(-0.3, "", -1), 0), "[--------------------]   0.0%  ETA --");
  EXPECT_EQ(FormatProgressLine(MakeProgress(std::nan(""), "", -1), 0), "[--------------------]   0.0%  ETA --");
}

TEST(ProgressLine, LongDetailIsTruncatedToWidthKeepingEta) {
  const std::string detail = "brick v=1.30 m/s O.2 gen 12 best 0.01234 and a lot more text that does not fit";
  const std::string line = FormatProgressLine(MakeProgress(0.5, detail, 75), 60);
  EXPECT_EQ(line.size(), 60u);
  EXPECT_EQ(line, "[##########----------]  50.0%  brick v=1.30 m/...  ETA 1m15s");
}

TEST(ProgressLine, TruncationCountsCodePointsNotBytes) {
  const std::string detail = "Glas \xC3\xA4\xC3\xB6\xC3\xBC \xC3\xA4\xC3\xB6\xC3\xBC \xC3\xA4\xC3\xB6\xC3\xBC and more";
  const std::string line = FormatProgressLine(MakeProgress(0.5, detail, 3), 48);
  EXPECT_EQ(DisplayWidth(line), 48u);
  EXPECT_EQ(line, "[##########----------]  50.0%  Glas \xC3\xA4...  ETA 3s");
}

TEST(ProgressLine, VeryNarrowWidthCutsTheWholeLine) {
  const std::string line = FormatProgressLine(MakeProgress(0.5, "brick", 3), 10);
  EXPECT_EQ(line, "[#########");
}

TEST(ProgressLine, FitsExactlyWithoutCutting) {
  const std::string full = "[##########----------]  50.0%  brick  ETA 3s";
  EXPECT_EQ(FormatProgressLine(MakeProgress(0.5, "brick", 3), full.size()), full);
}

TEST(Eta, Formats) {
  EXPECT_EQ(FormatEta(0), "0s");
  EXPECT_EQ(FormatEta(59.4), "59s");
  EXPECT_EQ(FormatEta(125), "2m05s");
  EXPECT_EQ(FormatEta(3720), "1h02m");
  EXPECT_EQ(FormatEta(-1), "--");
  EXPECT_EQ(FormatEta(INFINITY), "--");
}

TEST(StageText, DropsCountersAndTheirNames) {
  EXPECT_EQ(StageText("brick v=1.30 m/s O.2 gen 12 best 0.1234"), "brick v=1.30 m/s O.2");
  EXPECT_EQ(StageText("brick v=1.30 m/s O.2 gen 13 best 0.1"), StageText("brick v=1.30 m/s O.2 gen 12"));
  EXPECT_NE(StageText("brick v=1.30 m/s O.1 gen 12"), StageText("brick v=1.30 m/s O.2 gen 12"));
  EXPECT_NE(StageText("brick v=1.30 m/s O.2 gen 12"), StageText("brick v=1.50 m/s O.2 gen 12"));
  EXPECT_EQ(StageText("work-precision study of the flight integrators"),
            "work-precision study of the flight integrators");
  EXPECT_EQ(StageText(""), "");
}

TEST(RedrawPolicy, LogPrintsOncePerSecondAndOnStageChange) {
  using namespace std::chrono_literals;
  RedrawPolicy policy(/*tty=*/false);
  const auto t0 = RedrawPolicy::Clock::time_point{} + 100s;
  EXPECT_TRUE(policy.ShouldDraw("a", t0));
  EXPECT_FALSE(policy.ShouldDraw("a", t0 + 300ms));
  EXPECT_FALSE(policy.ShouldDraw("a", t0 + 999ms));
  EXPECT_TRUE(policy.ShouldDraw("a", t0 + 1000ms));
  EXPECT_TRUE(policy.ShouldDraw("b", t0 + 1100ms));  // stage changed
  EXPECT_FALSE(policy.ShouldDraw("b", t0 + 1200ms));
}

TEST(RedrawPolicy, TerminalRedrawsUpToTenTimesASecond) {
  using namespace std::chrono_literals;
  RedrawPolicy policy(/*tty=*/true);
  const auto t0 = RedrawPolicy::Clock::time_point{} + 100s;
  EXPECT_TRUE(policy.ShouldDraw("a", t0));
  EXPECT_FALSE(policy.ShouldDraw("a", t0 + 50ms));
  EXPECT_TRUE(policy.ShouldDraw("a", t0 + 100ms));
  EXPECT_TRUE(policy.ShouldDraw("b", t0 + 120ms));
}

}  // namespace
}  // namespace sorter::cli
