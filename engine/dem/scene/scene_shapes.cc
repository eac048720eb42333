#include "engine/dem/scene/scene_shapes.h"

#include "engine/dem/transport/builtin_clump_libraries.h"

namespace sorter::engine::dem {

std::string ResolveLibraryTemplate(const std::string& reference, ClumpTemplate* out, double* library_density) {
  const size_t colon = reference.find(':');
  if (colon == std::string::npos) {
    return "must be \"<library>:<template>\", e.g. \"brick:brick_c0_s0\", got \"" + reference + "\"";
  }
  ClumpLibrary library;
  if (std::string e = LoadBuiltinClumpLibrary(reference.substr(0, colon), &library); !e.empty()) return e;
  const std::string name = reference.substr(colon + 1);
  for (const ClumpTemplate& t : library.templates) {
    if (t.name == name) {
      *out = t;
      *library_density = library.density;
      return "";
    }
  }
  return "unknown template '" + name + "' in built-in clump library '" + reference.substr(0, colon) + "' (" +
         std::to_string(library.templates.size()) + " templates, e.g. '" +
         (library.templates.empty() ? std::string() : library.templates.front().name) + "')";
}

}  // namespace sorter::engine::dem
