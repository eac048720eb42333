#include "engine/fluid/csv_field_import.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <istream>
#include <sstream>
#include <vector>

#include "engine/fluid/csv_field_columns.h"
#include "engine/fluid/grid_from_points.h"

namespace sorter::engine::fluid {
namespace {

constexpr long long kProgressEvery = 65536;

Eigen::Vector3d AxisVector(CsvAxis a) {
  switch (a) {
    case CsvAxis::kX: return Eigen::Vector3d::UnitX();
    case CsvAxis::kY: return Eigen::Vector3d::UnitY();
    case CsvAxis::kZ: return Eigen::Vector3d::UnitZ();
    case CsvAxis::kMinusX: return -Eigen::Vector3d::UnitX();
    case CsvAxis::kMinusY: return -Eigen::Vector3d::UnitY();
    case CsvAxis::kMinusZ: return -Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitX();
}

CsvAxis DefaultAcross(CsvAxis jet) {
  return jet == CsvAxis::kY || jet == CsvAxis::kMinusY ? CsvAxis::kZ : CsvAxis::kY;
}

EngineError ValidateOptions(const CsvFieldImportOptions& o) {
  if (!(std::isfinite(o.scale) && o.scale > 0.0)) return EngineError::Invalid("csv_import.scale: must be > 0");
  if (!(std::isfinite(o.slab_width) && o.slab_width > 0.0))
    return EngineError::Invalid("csv_import.slab_width: must be > 0 m");
  if (!(o.grid_tolerance > 0.0 && o.grid_tolerance <= 0.1))
    return EngineError::Invalid("csv_import.grid_tolerance: must be in (0, 0.1]");
  if (!o.origin.allFinite()) return EngineError::Invalid("csv_import.origin: must be finite");
  const CsvAxis across = o.across_axis.value_or(DefaultAcross(o.jet_axis));
  if (AxisVector(o.jet_axis).cross(AxisVector(across)).squaredNorm() == 0.0)
    return EngineError::Invalid(std::string("csv_import.across_axis: ") + CsvAxisName(across) +
                                " is parallel to the jet axis " + CsvAxisName(o.jet_axis));
  return EngineError::Ok();
}

// Parses one number field; a leading '+' is allowed (some writers emit it).
bool ParseNumber(std::string_view text, double* out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && end == text.data() + text.size();
}

EngineError BadValue(long long line, int field, const std::string& name, std::string_view text, const char* why) {
  return EngineError::Invalid("csv line " + std::to_string(line) + ", column " + std::to_string(field + 1) + " (\"" +
                              name + "\"): \"" + std::string(text) + "\" " + why);
}

}  // namespace

const char* CsvFieldFormatName(CsvFieldFormat f) {
  switch (f) {
    case CsvFieldFormat::kAuto: return "auto";
    case CsvFieldFormat::kFluent: return "fluent";
    case CsvFieldFormat::kOpenFoam: return "openfoam";
  }
  return "?";
}

bool ParseCsvFieldFormat(std::string_view name, CsvFieldFormat* out) {
  for (CsvFieldFormat f : {CsvFieldFormat::kAuto, CsvFieldFormat::kFluent, CsvFieldFormat::kOpenFoam}) {
    if (name == CsvFieldFormatName(f)) {
      *out = f;
      return true;
    }
  }
  return false;
}

const char* CsvAxisName(CsvAxis a) {
  switch (a) {
    case CsvAxis::kX: return "x";
    case CsvAxis::kY: return "y";
    case CsvAxis::kZ: return "z";
    case CsvAxis::kMinusX: return "-x";
    case CsvAxis::kMinusY: return "-y";
    case CsvAxis::kMinusZ: return "-z";
  }
  return "?";
}

bool ParseCsvAxis(std::string_view name, CsvAxis* out) {
  for (CsvAxis a : {CsvAxis::kX, CsvAxis::kY, CsvAxis::kZ, CsvAxis::kMinusX, CsvAxis::kMinusY, CsvAxis::kMinusZ}) {
    if (name == CsvAxisName(a) || (name.size() == 2 && name[0] == '+' && name.substr(1) == CsvAxisName(a))) {
      *out = a;
      return true;
    }
  }
  return false;
}

EngineError ImportCsvField(std::istream& in, const CsvFieldImportOptions& options, std::shared_ptr<const GridField>* out,
                           CsvFieldImportReport* report) {
  if (EngineError e = ValidateOptions(options); !e.ok()) return e;
  // CSV -> nozzle frame: rows a, y, n in CSV components (signed unit vectors, so the
  // products below are exact).
  Eigen::Matrix3d rotation;
  const Eigen::Vector3d a = AxisVector(options.jet_axis);
  const Eigen::Vector3d y = AxisVector(options.across_axis.value_or(DefaultAcross(options.jet_axis)));
  rotation.row(0) = a;
  rotation.row(1) = y;
  rotation.row(2) = a.cross(y);

  CsvFieldColumns columns;
  bool have_header = false;
  std::vector<FieldSample> samples;
  long long line_number = 0, bytes = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    bytes += static_cast<long long>(line.size()) + 1;
    if (options.progress && line_number % kProgressEvery == 0) options.progress(line_number, bytes);
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string_view> fields = SplitCsvFields(line);
    if (!have_header) {
      if (EngineError e = MatchCsvFieldColumns(fields, options.format, line_number, &columns); !e.ok()) return e;
      have_header = true;
      continue;
    }
    if (static_cast<int>(fields.size()) != columns.field_count) {
      return EngineError::Invalid("csv line " + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                                  " fields, the header has " + std::to_string(columns.field_count));
    }
    double values[6];
    for (int role = 0; role < 6; ++role) {
      const int f = role < 3 ? columns.coordinate[role] : columns.velocity[role - 3];
      if (!ParseNumber(fields[f], &values[role]))
        return BadValue(line_number, f, columns.name[role], fields[f], "is not a number");
      if (!std::isfinite(values[role])) return BadValue(line_number, f, columns.name[role], fields[f], "is not finite");
    }
    FieldSample s;
    const Eigen::Vector3d p_csv(values[0], values[1], values[2]);
    s.p = rotation * ((p_csv - options.origin) * options.scale);
    s.u = rotation * Eigen::Vector3d(values[3], values[4], values[5]);
    s.line = line_number;
    samples.push_back(s);
  }
  if (in.bad()) return EngineError::Invalid("csv: read error after line " + std::to_string(line_number));
  if (options.progress) options.progress(line_number, bytes);
  if (!have_header) return EngineError::Invalid("csv: no header line (the file is empty)");
  if (samples.empty()) return EngineError::Invalid("csv: a header but no data lines");

  double extent = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    double lo = samples.front().p[axis], hi = lo;
    for (const FieldSample& s : samples) {
      lo = std::min(lo, s.p[axis]);
      hi = std::max(hi, s.p[axis]);
    }
    extent = std::max(extent, hi - lo);
  }
  if (!(extent > 0.0)) return EngineError::Invalid("csv: all " + std::to_string(samples.size()) + " points coincide");

  GridFromPointsResult grid;
  if (EngineError e = GridFromPoints(samples, options.grid_tolerance * extent, options.slab_width, &grid); !e.ok())
    return EngineError::Invalid("csv: " + e.message);
  std::shared_ptr<const GridField> field;
  if (EngineError e = GridField::Create(std::move(grid.data), &field); !e.ok()) return e;
  if (report != nullptr) {
    report->format = columns.format;
    report->points = static_cast<long long>(samples.size());
    report->extruded = grid.extruded;
    report->nx = field->nx();
    report->ny = field->ny();
    report->nz = field->nz();
  }
  *out = std::move(field);
  return EngineError::Ok();
}

EngineError ImportCsvField(std::string_view text, const CsvFieldImportOptions& options,
                           std::shared_ptr<const GridField>* out, CsvFieldImportReport* report) {
  std::istringstream in{std::string(text)};
  return ImportCsvField(in, options, out, report);
}

}  // namespace sorter::engine::fluid
