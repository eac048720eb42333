#include "engine/fluid/csv_field_columns.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace sorter::engine::fluid {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Accepted names (lower case) of the six roles x, y, z, u_x, u_y, u_z.
using RoleNames = std::array<std::vector<std::string_view>, 6>;

const RoleNames& FluentNames() {
  static const RoleNames names = {{{"x-coordinate"},
                                   {"y-coordinate"},
                                   {"z-coordinate"},
                                   {"x-velocity"},
                                   {"y-velocity"},
                                   {"z-velocity"}}};
  return names;
}

const RoleNames& OpenFoamNames() {
  static const RoleNames names = {{{"x", "points:0", "points_0", "points_x"},
                                   {"y", "points:1", "points_1", "points_y"},
                                   {"z", "points:2", "points_2", "points_z"},
                                   {"u_0", "u:0", "u_x", "ux"},
                                   {"u_1", "u:1", "u_y", "uy"},
                                   {"u_2", "u:2", "u_z", "uz"}}};
  return names;
}

// Index of the first role of `names` missing from `lowered`, or -1 when all are present.
int Match(const std::vector<std::string>& lowered, const RoleNames& names, int* index) {
  for (int role = 0; role < 6; ++role) {
    index[role] = -1;
    for (size_t f = 0; f < lowered.size() && index[role] < 0; ++f) {
      if (std::find(names[role].begin(), names[role].end(), lowered[f]) != names[role].end())
        index[role] = static_cast<int>(f);
    }
    if (index[role] < 0) return role;
  }
  return -1;
}

std::string Quoted(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  return s;
}

std::string Alternatives(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "\"" : "\" or \"") + std::string(n);
  return s + "\"";
}

}  // namespace

std::vector<std::string_view> SplitCsvFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
  return fields;
}

EngineError MatchCsvFieldColumns(const std::vector<std::string_view>& header, CsvFieldFormat wanted, long long line,
                                 CsvFieldColumns* out) {
  std::vector<std::string> lowered;
  for (std::string_view h : header) lowered.push_back(Lower(h));
  const std::string where = "csv line " + std::to_string(line) + " (header): ";
  int index[6];
  CsvFieldFormat matched = CsvFieldFormat::kAuto;
  if (wanted == CsvFieldFormat::kAuto) {
    if (Match(lowered, FluentNames(), index) < 0) {
      matched = CsvFieldFormat::kFluent;
    } else if (Match(lowered, OpenFoamNames(), index) < 0) {
      matched = CsvFieldFormat::kOpenFoam;
    } else {
      return EngineError::Invalid(where +
                                  "neither Fluent columns (x-coordinate, ..., z-velocity) nor OpenFOAM columns "
                                  "(x, y, z, U_0, U_1, U_2 or Points:0..2, U:0..2); the header has " +
                                  Quoted(header));
    }
  } else {
    const RoleNames& names = wanted == CsvFieldFormat::kFluent ? FluentNames() : OpenFoamNames();
    if (const int missing = Match(lowered, names, index); missing >= 0) {
      return EngineError::Invalid(where + "no column " + Alternatives(names[missing]) + " (" +
                                  CsvFieldFormatName(wanted) + " format); the header has " + Quoted(header));
    }
    matched = wanted;
  }
  CsvFieldColumns c;
  c.format = matched;
  for (int r = 0; r < 3; ++r) {
    c.coordinate[r] = index[r];
    c.velocity[r] = index[3 + r];
  }
  for (int r = 0; r < 6; ++r) c.name[r] = std::string(header[index[r]]);
  c.field_count = static_cast<int>(header.size());
  *out = c;
  return EngineError::Ok();
}

}  // namespace sorter::engine::fluid
