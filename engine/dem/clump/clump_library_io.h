// The clump library of one material as a small plain-text file (data/clumps/*.clumps),
// its reader, writer and validation. The engine has no JSON library, and a line format is
// easy to diff and to review in a data commit.
//
// Format, version 1 (one record per line; tokens separated by blanks):
//
//   # free comment lines (kept by the reader as `comments`, written back verbatim)
//   sorter-clump-library 1
//   material <name> <density kg/m^3>
//   clump <name> <sieve class lower mm> <sieve class upper mm> <sphere count>
//   sphere <x mm> <y mm> <z mm> <radius mm>       (sphere count lines follow each clump)
//
// Lengths are in millimetres (what the sieve classes are quoted in); the reader converts
// to metres. The writer prints lengths with 4 decimals (0.1 um), and the generator rounds
// to that grid before writing, so a written library reads back unchanged.
//
// Validation (ValidateClumpLibrary, also run by the reader): every template valid
// (clump_template.h), names unique, the material of every template the file's, and the
// size class inside the seed's sieve range 3.5..5.65 mm with the template's smallest
// dimension (shape_data.h) inside its class. Errors name the template.
#pragma once

#include <string>
#include <vector>

#include "engine/dem/clump/clump_template.h"

namespace sorter::engine {

inline constexpr double kSieveSizeMin = 3.5e-3;   // m, PHYSICS.md §2
inline constexpr double kSieveSizeMax = 5.65e-3;  // m
inline constexpr int kClumpLibraryFormatVersion = 1;

struct SieveClass {
  double lower = 0.0;  // m, smallest dimension >= lower
  double upper = 0.0;  // m, smallest dimension <= upper
};

struct ClumpLibrary {
  std::string material;                 // e.g. "brick"
  double density = 0.0;                 // kg/m^3
  std::vector<std::string> comments;    // header comment lines, without the leading "# "
  std::vector<ClumpTemplate> templates;
  std::vector<SieveClass> size_class;   // one per template
};

// Empty when valid; otherwise a message naming the first bad template.
std::string ValidateClumpLibrary(const ClumpLibrary& library);

// The file text of `library` (format above).
std::string FormatClumpLibrary(const ClumpLibrary& library);

// Parses and validates; on error returns a message (with the line number for syntax
// errors) and leaves *library unspecified.
std::string ParseClumpLibrary(const std::string& text, ClumpLibrary* library);

// Reads `path` and parses it; an unreadable file is an error naming the path.
std::string LoadClumpLibraryFile(const std::string& path, ClumpLibrary* library);

}  // namespace sorter::engine
