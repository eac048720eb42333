// The clump libraries every worker carries: data/clumps/*.clumps compiled into the
// binary (CMakeLists.txt here), so a run never depends on a data path on the worker.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/dem/clump/clump_library_io.h"

namespace sorter::engine::dem {

// (name, file text) of each built-in library, e.g. ("brick", ...).
const std::vector<std::pair<std::string, std::string>>& BuiltinClumpLibraryTexts();

std::vector<std::string> BuiltinClumpLibraryNames();

// Parses the named library; an unknown name is an error listing the known ones.
std::string LoadBuiltinClumpLibrary(const std::string& name, ClumpLibrary* out);

}  // namespace sorter::engine::dem
