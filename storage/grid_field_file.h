// Grid air-field files: one single-nozzle velocity field on a rectilinear grid (the
// engine's GridField, engine/fluid/grid_field.h) in HDF5, written by sorter-field-import
// (tools/field_import) and read by whoever builds a sorting scene's nozzle bar.
//
// Layout (HDF5 1.10 file format, contiguous float64 datasets, strings as scalar
// variable-length UTF-8, as in FORMAT.md's general conventions):
//
//   /grid                   group
//     @format               "sorter-grid-field" (optional on read; if present it must be this)
//     @format_version       1
//     @units                "m, m/s": coordinates in m, velocity in m/s (the only value read back)
//     @source               free text: where the field came from (export file, solver, case)
//     @frame                the nozzle frame, in words (see below)
//     x   (nx)              node coordinates along the jet axis a, strictly increasing; @units "m"
//     y   (ny)              along the across-the-bar axis y; @units "m"
//     z   (nz)              along n = a x y; @units "m"
//     u   (nx, ny, nz, 3)   velocity at the nodes, components along (a, y, n); @units "m/s"
//
// The frame is the nozzle's (engine/fluid/single_nozzle_field.h): origin at the nozzle centre
// midway between its two outlets, the air blowing along +x.
//
// Storage knows nothing of the engine: the record is plain arrays in the GridField's own
// layout (GridFieldData: x, y, z, u), so converting is a move of four vectors, and the
// engine's GridField::Create does the physical validation (monotonic, finite) on read.
// The writer writes <path>.tmp and renames it, so <path> appears only complete.
#pragma once

#include <string>
#include <vector>

#include "storage/status.h"

namespace sorter::storage {

struct GridFieldRecord {
  std::vector<double> x, y, z;  // m, node coordinates (nozzle frame a, y, n)
  std::vector<double> u;        // m/s, 3 nx ny nz values, C order of (nx, ny, nz, 3)
  std::string source;           // provenance text; may be empty
};

// InvalidArgument when an axis is empty, u has not 3 nx ny nz values, or source holds a NUL
// byte; IoError when HDF5 or the file system refuses.
Status WriteGridFieldFile(const std::string& path, const GridFieldRecord& record);

// NotFound when the file or /grid is missing; Corruption when a dataset is missing or has
// the wrong shape or @units is missing; InvalidArgument when @units is not "m, m/s" or
// @format names another format.
Status ReadGridFieldFile(const std::string& path, GridFieldRecord* out);

}  // namespace sorter::storage
