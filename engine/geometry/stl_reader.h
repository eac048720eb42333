// STL import: ASCII and binary, into a welded, validated TriangleMesh.
//
// Format detection: a binary STL is an 80-byte header, a little-endian uint32 triangle
// count n, then n records of 50 bytes (normal, three corners as float32, a uint16
// attribute). A file whose size is exactly 84 + 50 n is binary, even when its header
// starts with "solid" (many exporters write that). Otherwise a file that starts with
// "solid" is parsed as ASCII; anything else is a binary file of the wrong size
// (truncated or padded) and refused as Corruption naming both sizes.
//
// Stored facet normals are ignored (see triangle_mesh.h); coordinates are multiplied by
// `scale` first (CAD files are usually in millimetres: scale = 1e-3), then welded,
// validated and built as in BuildMeshFromSoup. Errors name the problem and, where there
// is one, the triangle index (0-based, in file order) or the line of an ASCII file.
#pragma once

#include <filesystem>
#include <string_view>

#include "engine/geometry/triangle_mesh.h"

namespace sorter::engine::geometry {

struct StlReadOptions {
  // File units -> m. Default 1 (file in metres); 1e-3 for millimetres. REQUIRES > 0.
  double scale = 1.0;
  // Welding, degeneracy and closure checks, in m after scaling (see triangle_mesh.h).
  // Float STL coordinates near 1 m carry ~6e-8 m rounding, so the default weld tolerance
  // here is 1e-7 m rather than the mesh builder's 1e-9 m.
  MeshBuildOptions mesh = {.weld_tolerance = 1e-7, .min_triangle_area = 1e-12, .require_closed = false};
};

StlReadOptions DefaultStlReadOptions();

// Reads and builds *out; on error *out is untouched.
Status ReadStlFile(const std::filesystem::path& path, const StlReadOptions& options, WallProperties properties,
                   TriangleMesh* out);

// The same from bytes already in memory (tests, uploads). `source` names them in errors.
Status ParseStl(std::string_view bytes, std::string_view source, const StlReadOptions& options,
                WallProperties properties, TriangleMesh* out);

}  // namespace sorter::engine::geometry
