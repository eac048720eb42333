#include "engine/dem/clump/clump_library_io.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/dem/clump/shape_data.h"

namespace sorter::engine {

namespace {

std::string Mm(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", metres * 1e3);
  // "-0.0000" and "0.0000" must not differ between runs that round to zero from either side.
  if (std::string(buf) == "-0.0000") return "0.0000";
  return buf;
}

bool ParseDouble(const std::string& token, double* out) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

}  // namespace

std::string ValidateClumpLibrary(const ClumpLibrary& library) {
  if (library.material.empty()) return "clump library without a material";
  if (!(library.density > 0.0) || !std::isfinite(library.density)) {
    return "clump library '" + library.material + "': density must be finite and > 0";
  }
  if (library.templates.size() != library.size_class.size()) {
    return "clump library '" + library.material + "': one size class per template required";
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < library.templates.size(); ++i) {
    const ClumpTemplate& t = library.templates[i];
    if (std::string e = ValidateClumpTemplate(t); !e.empty()) return e;
    const std::string who = "clump template '" + t.name + "': ";
    if (!names.insert(t.name).second) return who + "name used twice";
    if (t.material != library.material) {
      return who + "material '" + t.material + "' in the library of '" + library.material + "'";
    }
    const SieveClass& c = library.size_class[i];
    // 1 nm slack: class edges read from text ("5.6500" mm) may differ from the constants by
    // an ulp; the file's grid is 0.1 um, so nothing real hides in the slack.
    constexpr double kSlack = 1e-9;
    if (!(c.lower >= kSieveSizeMin - kSlack) || !(c.upper <= kSieveSizeMax + kSlack) ||
        !(c.lower < c.upper)) {
      return who + "size class [" + Mm(c.lower) + ", " + Mm(c.upper) +
             "] mm is not inside the sieve range [3.5, 5.65] mm";
    }
    const double w = SmallestDimension(t);
    if (!(w >= c.lower && w <= c.upper)) {
      return who + "smallest dimension " + Mm(w) + " mm outside its size class [" + Mm(c.lower) +
             ", " + Mm(c.upper) + "] mm";
    }
  }
  return {};
}

std::string FormatClumpLibrary(const ClumpLibrary& library) {
  std::ostringstream out;
  for (const auto& c : library.comments) out << "# " << c << '\n';
  out << "sorter-clump-library " << kClumpLibraryFormatVersion << '\n';
  char density[64];
  std::snprintf(density, sizeof density, "%.6g", library.density);
  out << "material " << library.material << ' ' << density << '\n';
  for (std::size_t i = 0; i < library.templates.size(); ++i) {
    const ClumpTemplate& t = library.templates[i];
    out << "clump " << t.name << ' ' << Mm(library.size_class[i].lower) << ' '
        << Mm(library.size_class[i].upper) << ' ' << t.sphere_count() << '\n';
    for (int s = 0; s < t.sphere_count(); ++s) {
      out << "sphere " << Mm(t.offsets[s].x()) << ' ' << Mm(t.offsets[s].y()) << ' '
          << Mm(t.offsets[s].z()) << ' ' << Mm(t.radii[s]) << '\n';
    }
  }
  return out.str();
}

std::string ParseClumpLibrary(const std::string& text, ClumpLibrary* library) {
  *library = ClumpLibrary{};
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_version = false, have_material = false;
  int spheres_due = 0;  // sphere lines still expected for the last clump
  auto error = [&](const std::string& what) {
    return "clump library line " + std::to_string(line_no) + ": " + what;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line[0] == '#') {
      library->comments.push_back(line.rfind("# ", 0) == 0 ? line.substr(2) : line.substr(1));
      continue;
    }
    const std::vector<std::string> tok = Tokens(line);
    if (tok.empty()) continue;
    if (!have_version) {
      if (tok.size() != 2 || tok[0] != "sorter-clump-library") return error("missing header");
      if (tok[1] != std::to_string(kClumpLibraryFormatVersion)) {
        return error("unsupported format version " + tok[1]);
      }
      have_version = true;
      continue;
    }
    if (spheres_due > 0) {
      double v[4];
      if (tok.size() != 5 || tok[0] != "sphere" || !ParseDouble(tok[1], &v[0]) ||
          !ParseDouble(tok[2], &v[1]) || !ParseDouble(tok[3], &v[2]) ||
          !ParseDouble(tok[4], &v[3])) {
        return error("expected 'sphere x y z r' for clump '" + library->templates.back().name + "'");
      }
      library->templates.back().offsets.emplace_back(v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3);
      library->templates.back().radii.push_back(v[3] * 1e-3);
      --spheres_due;
      continue;
    }
    if (tok[0] == "material") {
      if (have_material || tok.size() != 3 || !ParseDouble(tok[2], &library->density)) {
        return error("expected one 'material name density'");
      }
      library->material = tok[1];
      have_material = true;
    } else if (tok[0] == "clump") {
      double lo = 0, hi = 0;
      int count = 0;
      const auto [p, ec] = tok.size() == 5
                               ? std::from_chars(tok[4].data(), tok[4].data() + tok[4].size(), count)
                               : std::from_chars_result{nullptr, std::errc::invalid_argument};
      if (!have_material || ec != std::errc() || p != tok[4].data() + tok[4].size() ||
          !ParseDouble(tok[2], &lo) || !ParseDouble(tok[3], &hi)) {
        return error("expected 'clump name lower upper count' after 'material'");
      }
      if (count < kMinClumpSpheres || count > kMaxClumpSpheres) {
        return "clump template '" + tok[1] + "': " + std::to_string(count) +
               " spheres, allowed " + std::to_string(kMinClumpSpheres) + ".." +
               std::to_string(kMaxClumpSpheres);
      }
      ClumpTemplate t;
      t.name = tok[1];
      t.material = library->material;
      library->templates.push_back(std::move(t));
      library->size_class.push_back({lo * 1e-3, hi * 1e-3});
      spheres_due = count;
    } else {
      return error("unknown record '" + tok[0] + "'");
    }
  }
  if (!have_version) return "clump library: empty or missing header";
  if (spheres_due > 0) return error("file ends inside clump '" + library->templates.back().name + "'");
  return ValidateClumpLibrary(*library);
}

std::string LoadClumpLibraryFile(const std::string& path, ClumpLibrary* library) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot read clump library '" + path + "'";
  std::ostringstream text;
  text << in.rdbuf();
  std::string e = ParseClumpLibrary(text.str(), library);
  return e.empty() ? e : path + ": " + e;
}

}  // namespace sorter::engine
