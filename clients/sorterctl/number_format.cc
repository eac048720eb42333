#include "clients/sorterctl/number_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace sorter::cli {

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string Percent(double fraction) { return Fixed(100.0 * fraction, 1); }

std::string RateWithInterval(double rate, double lo, double hi) {
  if (!std::isfinite(rate)) return "-";
  return Percent(rate) + " [" + Percent(lo) + ", " + Percent(hi) + "]";
}

std::string Shortest(double value) {
  if (std::isnan(value)) return "nan";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, end) : Fixed(value, 17);
}

std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace sorter::cli
