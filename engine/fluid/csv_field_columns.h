// The columns of a CFD export's CSV header (csv_field_import.h): which fields hold the
// coordinates and the velocity components, by the names Fluent and OpenFOAM/ParaView give
// them. Names are compared lower-cased, without surrounding quotes and spaces.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/fluid/csv_field_import.h"

namespace sorter::engine::fluid {

// Splits one CSV line at commas (no quoted commas: CFD exports write none) and trims
// spaces, tabs and surrounding double quotes of each field. A single trailing empty field
// (a line ending in a comma) is dropped.
std::vector<std::string_view> SplitCsvFields(std::string_view line);

struct CsvFieldColumns {
  CsvFieldFormat format = CsvFieldFormat::kAuto;  // the format that matched
  int coordinate[3] = {-1, -1, -1};                // 0-based field index of x, y, z
  int velocity[3] = {-1, -1, -1};                  // of u_x, u_y, u_z
  std::string name[6];                             // as written in the header: x, y, z, u_x, u_y, u_z
  int field_count = 0;                             // fields per line
};

// InvalidConfig naming the line and the missing column and listing the header's names.
EngineError MatchCsvFieldColumns(const std::vector<std::string_view>& header, CsvFieldFormat wanted, long long line,
                                 CsvFieldColumns* out);

}  // namespace sorter::engine::fluid
