// RFC 4180 quoting of one CSV field: as is unless it holds a comma, a quote or a line break,
// then in quotes with quotes doubled. Every `--format csv` output of sorterctl uses it.
#pragma once

#include <string>

namespace sorter::cli {

inline std::string CsvQuote(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace sorter::cli
