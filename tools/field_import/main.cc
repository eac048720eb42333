// sorter-field-import: reads a Fluent or OpenFOAM CSV export of one nozzle's air field (a
// volume or a 2D cut plane on a rectilinear grid), turns it into the nozzle frame and
// writes it as a grid air-field file (storage/grid_field_file.h) for the sorting run.
//
//   sorter-field-import --in export.csv --format fluent|openfoam|auto --axis x|y|z
//                       [--across y] [--scale 0.001] [--origin X,Y,Z] [--slab-width 0.005]
//                       [--tolerance 1e-6] [--source TEXT] --out field.h5
//
// --axis: the CSV axis the air blows along; --across: the CSV axis along the bar (default
// y, or z when the jet is along y); both may carry a sign, written --axis=-z. --scale:
// metres per CSV length unit (0.001 for a mesh in mm); --origin: the nozzle centre, midway
// between its outlets, in CSV coordinates and units. Progress goes to stderr; exit status
// 0 on success, 1 on a bad file, 2 on bad arguments.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/build_info.h"
#include "engine/fluid/csv_field_import.h"
#include "storage/grid_field_file.h"

namespace {

using namespace sorter::engine::fluid;

long long FileSize(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : 0;
}

double MaxSpeed(const GridFieldData& d) {
  double max2 = 0.0;
  for (size_t i = 0; i + 2 < d.u.size(); i += 3)
    max2 = std::max(max2, d.u[i] * d.u[i] + d.u[i + 1] * d.u[i + 1] + d.u[i + 2] * d.u[i + 2]);
  return std::sqrt(max2);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sorter-field-import: a CFD export (CSV) of one nozzle's air field -> grid field file (HDF5)"};
  app.set_version_flag("--version", sorter::engine::VersionLine("sorter-field-import"));
  std::string in_path, out_path, format_name = "auto", axis_name = "x", across_name, source;
  double scale = 1.0, slab_width = 5e-3, tolerance = 1e-6;
  std::vector<double> origin;
  app.add_option("--in", in_path, "CSV export (Fluent ASCII or OpenFOAM/ParaView CSV)")->required();
  app.add_option("--format", format_name, "fluent, openfoam or auto (from the header)")->capture_default_str();
  app.add_option("--axis", axis_name, "CSV axis the air blows along: x, y, z, -x, -y, -z (write --axis=-z)")
      ->capture_default_str();
  app.add_option("--across", across_name, "CSV axis along the bar (default y, or z when the jet is along y)");
  app.add_option("--scale", scale, "metres per CSV length unit (0.001 for mm)")->capture_default_str();
  app.add_option("--origin", origin, "nozzle centre in CSV coordinates, X,Y,Z (CSV units; default 0,0,0)")
      ->expected(3)
      ->delimiter(',');
  app.add_option("--slab-width", slab_width, "m, width a 2D plane normal to the bar axis is extruded to")
      ->capture_default_str();
  app.add_option("--tolerance", tolerance, "grid-line tolerance, fraction of the largest extent")->capture_default_str();
  app.add_option("--source", source, "provenance text stored in the file (default: the input path)");
  app.add_option("--out", out_path, "grid field file to write (.h5)")->required();
  CLI11_PARSE(app, argc, argv);

  CsvFieldImportOptions options;
  if (!ParseCsvFieldFormat(format_name, &options.format)) {
    std::fprintf(stderr, "sorter-field-import: --format %s: must be fluent, openfoam or auto\n", format_name.c_str());
    return 2;
  }
  if (!ParseCsvAxis(axis_name, &options.jet_axis)) {
    std::fprintf(stderr, "sorter-field-import: --axis %s: must be x, y, z, -x, -y or -z\n", axis_name.c_str());
    return 2;
  }
  if (!across_name.empty()) {
    CsvAxis across;
    if (!ParseCsvAxis(across_name, &across)) {
      std::fprintf(stderr, "sorter-field-import: --across %s: must be x, y, z, -x, -y or -z\n", across_name.c_str());
      return 2;
    }
    options.across_axis = across;
  }
  if (!origin.empty()) options.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  options.scale = scale;
  options.slab_width = slab_width;
  options.grid_tolerance = tolerance;

  std::ifstream in(in_path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "sorter-field-import: cannot open %s\n", in_path.c_str());
    return 1;
  }
  const long long total = FileSize(in_path);
  options.progress = [&](long long lines, long long bytes) {
    const double percent = total > 0 ? 100.0 * static_cast<double>(bytes) / static_cast<double>(total) : 100.0;
    std::fprintf(stderr, "\rreading %s: %5.1f %% (%lld lines)", in_path.c_str(), std::min(percent, 100.0), lines);
  };

  std::shared_ptr<const GridField> field;
  CsvFieldImportReport report;
  const sorter::engine::EngineError e = ImportCsvField(in, options, &field, &report);
  std::fprintf(stderr, "\n");
  if (!e.ok()) {
    std::fprintf(stderr, "sorter-field-import: %s: %s\n", in_path.c_str(), e.message.c_str());
    return 1;
  }

  const GridFieldData& d = field->data();
  sorter::storage::GridFieldRecord record{d.x, d.y, d.z, d.u, source.empty() ? in_path : source};
  if (sorter::Status s = sorter::storage::WriteGridFieldFile(out_path, record); !s.ok()) {
    std::fprintf(stderr, "sorter-field-import: %s\n", s.ToString().c_str());
    return 1;
  }
  const Aabb box = field->LocalBounds();
  std::fprintf(stderr,
               "%s: %s format, %lld points -> %d x %d x %d nodes (a, y, n)%s\n"
               "  box a [%g, %g] m, y [%g, %g] m, n [%g, %g] m; largest speed %.4g m/s\n"
               "wrote %s\n",
               in_path.c_str(), CsvFieldFormatName(report.format), report.points, report.nx, report.ny, report.nz,
               report.extruded ? ", a 2D plane extruded across the slab" : "", box.min.x(), box.max.x(), box.min.y(),
               box.max.y(), box.min.z(), box.max.z(), MaxSpeed(d), out_path.c_str());
  return 0;
}
