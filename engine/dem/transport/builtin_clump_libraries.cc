#include "engine/dem/transport/builtin_clump_libraries.h"

namespace sorter::engine::dem {

std::vector<std::string> BuiltinClumpLibraryNames() {
  std::vector<std::string> names;
  for (const auto& [name, text] : BuiltinClumpLibraryTexts()) names.push_back(name);
  return names;
}

std::string LoadBuiltinClumpLibrary(const std::string& name, ClumpLibrary* out) {
  std::string known;
  for (const auto& [n, text] : BuiltinClumpLibraryTexts()) {
    if (n == name) {
      const std::string error = ParseClumpLibrary(text, out);
      return error.empty() ? "" : "built-in clump library '" + name + "': " + error;
    }
    known += (known.empty() ? "" : ", ") + n;
  }
  return "unknown clump library '" + name + "'; built-in: " + known;
}

}  // namespace sorter::engine::dem
