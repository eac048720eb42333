// How sorterctl prints numbers: fixed decimals and percentages for tables, rates with
// their intervals, the shortest round-trip form and quoted text for CSV.
#pragma once

#include <string>

namespace sorter::cli {

std::string Fixed(double value, int decimals);  // "-" when not finite
std::string Percent(double fraction);           // 0.931 -> "93.1"
// "93.1 [90.2, 95.3]"; "-" without a rate.
std::string RateWithInterval(double rate, double lo, double hi);
// The shortest text that reads back to the same double ("nan" for NaN).
std::string Shortest(double value);
// CSV field: quoted (with doubled quotes) when it holds a comma, quote or line break.
std::string CsvText(const std::string& text);

}  // namespace sorter::cli
