// The progress line of `sorterctl watch` and when to redraw it.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

#include "sorter/v1/job.pb.h"

namespace sorter::cli {

inline constexpr std::size_t kProgressBarCells = 20;

// "3s", "2m05s", "1h02m"; "--" when negative or not finite (unknown).
std::string FormatEta(double seconds);

// "[##########----------]  50.0%  brick v=1.30 m/s O.2 gen 12  ETA 3s".
// `width` is the number of columns available, 0 for no limit. A detail too long for the
// width is cut and ends in "..."; the line is never wider than `width`.
std::string FormatProgressLine(const v1::Progress& progress, std::size_t width);

// The part of a progress detail that names the stage, without the counters that change
// with every update: "brick v=1.30 m/s O.2 gen 12 best 0.5" -> "brick v=1.30 m/s O.2".
// The detail is cut before its first numeric word, and before the word naming that number.
std::string StageText(std::string_view detail);

// When to draw a progress update. On a terminal the line is redrawn in place, at most ten
// times a second; in a log, a line is written at most once a second, and whenever the
// stage (the `stage_key`, e.g. StageText of the detail) changes.
class RedrawPolicy {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RedrawPolicy(bool tty);

  // True if this update should be drawn; it then counts as drawn.
  bool ShouldDraw(std::string_view stage_key, Clock::time_point now);

 private:
  Clock::duration interval_;
  bool drawn_ = false;
  std::string last_key_;
  Clock::time_point last_draw_{};
};

}  // namespace sorter::cli
