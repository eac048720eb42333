// A plain-text table: a header row, a rule of dashes, then the rows; columns separated by
// two spaces, each left- or right-aligned.
#pragma once

#include <string>
#include <vector>

namespace sorter::cli {

enum class Align { kLeft, kRight };

struct TableColumn {
  std::string header;
  Align align = Align::kRight;
};

class TextTable {
 public:
  explicit TextTable(std::vector<TableColumn> columns);

  // Missing cells are blank; extra cells are dropped.
  void AddRow(std::vector<std::string> cells);
  bool empty() const { return rows_.empty(); }

  // Ends in a newline; no trailing spaces.
  std::string Render() const;

 private:
  std::vector<TableColumn> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace sorter::cli
