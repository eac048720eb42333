// Import of a CFD export (CSV) as a single-nozzle GridField (PHYSICS.md §4, source 2).
//
// Accepted files: comma-separated text, one header line naming the columns, one point per
// line after it; blank lines and lines starting with '#' are skipped, \r\n endings and
// spaces around fields are fine, columns besides the six below are ignored.
//
//   Fluent (File > Export > Solution Data, ASCII, comma delimiter):
//       nodenumber, x-coordinate, y-coordinate, z-coordinate, x-velocity, y-velocity, z-velocity
//   OpenFOAM (`sample`/`postProcess` with setFormat csv; ParaView's CSV of a foamToVTK
//   or reader output):
//       x,y,z,U_0,U_1,U_2   or  x,y,z,U_x,U_y,U_z   or  "Points:0".."Points:2","U:0".."U:2"
//       (also "Points_0", "U_X")
//
// Header names are matched without case, quotes and surrounding spaces; with
// CsvFieldFormat::kAuto the header decides (Fluent names first).
//
// Transform (CSV -> nozzle frame, single_nozzle_field.h): q = scale (p_csv - origin), then
// a = jet_axis, y = across_axis, n = a x y, each a signed CSV axis, so the frame is a proper
// rotation of the CSV's; velocities turn the same way and are not scaled (CFD exports write
// m/s even when the mesh is in mm). Points must lie on a rectilinear grid in that frame,
// i.e. the nozzle's axes must be parallel to CSV axes (grid_from_points.h explains the
// tolerance and the extrusion of a 2D plane normal to y).
//
// Errors name the line (1-based, counting every line of the file) and, for a bad value, the
// column (1-based) and its header name.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "engine/core/engine_error.h"
#include "engine/fluid/grid_field.h"

namespace sorter::engine::fluid {

enum class CsvFieldFormat { kAuto, kFluent, kOpenFoam };
enum class CsvAxis { kX, kY, kZ, kMinusX, kMinusY, kMinusZ };

const char* CsvFieldFormatName(CsvFieldFormat f);  // "auto", "fluent", "openfoam"
bool ParseCsvFieldFormat(std::string_view name, CsvFieldFormat* out);
const char* CsvAxisName(CsvAxis a);                // "x", ..., "-z"
bool ParseCsvAxis(std::string_view name, CsvAxis* out);

struct CsvFieldImportOptions {
  CsvFieldFormat format = CsvFieldFormat::kAuto;
  double scale = 1.0;               // m per CSV length unit; default 1 (m); 0.001 for mm
  CsvAxis jet_axis = CsvAxis::kX;   // the CSV axis the air blows along; default +x
  // The CSV axis across the bar (the row of outlets); default (empty): +y, or +z when the
  // jet is along y. REQUIRES: not parallel to jet_axis.
  std::optional<CsvAxis> across_axis;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // nozzle centre in CSV coordinates (CSV units); default 0
  double slab_width = 5e-3;         // m, y-width a 2D plane is extruded to; default 5 mm (the seed's pitch)
  // Coordinates closer than this fraction of the largest extent of the points form one grid
  // line; default 1e-6 (exports print 7-10 digits).
  double grid_tolerance = 1e-6;
  // Called every 65536 lines and once at the end with the lines and bytes read; may be empty.
  std::function<void(long long lines, long long bytes)> progress;
};

struct CsvFieldImportReport {
  CsvFieldFormat format = CsvFieldFormat::kAuto;  // the format the header matched
  long long points = 0;                           // data lines read
  bool extruded = false;                          // a y = const plane, extruded across the slab
  int nx = 0, ny = 0, nz = 0;                     // grid nodes along a, y, n
};

// InvalidConfig for bad options ("csv_import.scale: must be > 0") and for anything wrong in
// the file (see the header comment). `report` may be null.
EngineError ImportCsvField(std::istream& in, const CsvFieldImportOptions& options, std::shared_ptr<const GridField>* out,
                           CsvFieldImportReport* report = nullptr);
EngineError ImportCsvField(std::string_view text, const CsvFieldImportOptions& options,
                           std::shared_ptr<const GridField>* out, CsvFieldImportReport* report = nullptr);

}  // namespace sorter::engine::fluid
