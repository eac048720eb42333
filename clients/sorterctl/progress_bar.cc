#include "clients/sorterctl/progress_bar.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "clients/sorterctl/text_width.h"

namespace sorter::cli {
namespace {

std::string Bar(double fraction) {
  const auto filled = static_cast<std::size_t>(std::floor(fraction * kProgressBarCells + 1e-9));
  const std::size_t n = std::min(filled, kProgressBarCells);
  return "[" + std::string(n, '#') + std::string(kProgressBarCells - n, '-') + "]";
}

bool IsNumber(std::string_view word) {
  double value = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  return ec == std::errc() && end == word.data() + word.size();
}

bool IsAlphabetic(std::string_view word) {
  return !word.empty() &&
         std::all_of(word.begin(), word.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); });
}

std::vector<std::string_view> Words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    if (j > i) words.push_back(text.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace

std::string FormatEta(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  const long long s = std::llround(seconds);
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%llds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

std::string FormatProgressLine(const v1::Progress& progress, std::size_t width) {
  double fraction = progress.fraction();
  if (!std::isfinite(fraction)) fraction = 0;
  fraction = std::clamp(fraction, 0.0, 1.0);

  char percent[16];
  std::snprintf(percent, sizeof percent, "%5.1f%%", fraction * 100.0);
  const std::string head = Bar(fraction) + " " + percent;
  const std::string tail = "  ETA " + FormatEta(progress.eta_seconds());
  const std::string& detail = progress.detail();

  std::string line = head + (detail.empty() ? "" : "  " + detail) + tail;
  if (width == 0 || DisplayWidth(line) <= width) return line;

  // Cut the detail first; the bar, the percentage and the ETA are what matters.
  const std::size_t fixed = DisplayWidth(head) + 2 + DisplayWidth(tail);
  const std::string ellipsis = "...";
  if (!detail.empty() && width >= fixed + ellipsis.size() + 1) {
    return head + "  " + TruncateToWidth(detail, width - fixed - ellipsis.size()) + ellipsis + tail;
  }
  return TruncateToWidth(head + tail, width);
}

std::string StageText(std::string_view detail) {
  const std::vector<std::string_view> words = Words(detail);
  std::size_t keep = words.size();
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (IsNumber(words[i])) {
      keep = (i > 0 && IsAlphabetic(words[i - 1])) ? i - 1 : i;
      break;
    }
  }
  std::string out;
  for (std::size_t i = 0; i < keep; ++i) {
    if (i > 0) out += ' ';
    out += words[i];
  }
  return out;
}

RedrawPolicy::RedrawPolicy(bool tty)
    : interval_(tty ? std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(100))
                    : std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(1))) {}

bool RedrawPolicy::ShouldDraw(std::string_view stage_key, Clock::time_point now) {
  const bool draw = !drawn_ || stage_key != last_key_ || now - last_draw_ >= interval_;
  if (draw) {
    drawn_ = true;
    last_key_ = stage_key;
    last_draw_ = now;
  }
  return draw;
}

}  // namespace sorter::cli
