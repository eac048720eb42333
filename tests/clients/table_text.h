// Reading sorterctl's text tables back in tests: a table is its title line, a header, a
// rule, then rows up to a blank line or a "* =" footnote.
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace sorter::cli {

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The rows of the table under `title`, split into words (header and rule skipped).
inline std::vector<std::vector<std::string>> TableRows(const std::string& text, const std::string& title) {
  const std::vector<std::string> lines = Lines(text);
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] != title) continue;
    for (size_t j = i + 3; j < lines.size() && !lines[j].empty() && lines[j].rfind("* =", 0) != 0; ++j) {
      rows.push_back(Words(lines[j]));
    }
    return rows;
  }
  ADD_FAILURE() << "no table titled \"" << title << "\" in\n" << text;
  return rows;
}

}  // namespace sorter::cli
