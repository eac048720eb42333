// sorter-clump-library: writes the generated clump library of each seed material
// (engine/dem/clump/clump_generator.h) to DIR/<material>.clumps, and with --report prints
// each template's mass, projection areas and sphericity and the library's coverage of the
// seed's Tab. 3 ranges.
//
//   sorter-clump-library [--seed N] [--out DIR] [--report]
//
// Defaults: the generator's default seed (what data/clumps/ holds) and --out data/clumps.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "engine/core/build_info.h"
#include "engine/dem/clump/clump_generator.h"
#include "engine/dem/clump/mass_properties.h"
#include "engine/dem/clump/shape_data.h"

namespace {

using namespace sorter::engine;

int Usage() {
  std::fprintf(stderr, "usage: sorter-clump-library [--seed N] [--out DIR] [--report] [--version]\n");
  return 2;
}

void Report(const ClumpMaterialTarget& m, const ClumpLibrary& lib) {
  double mass_lo = 1e300, mass_hi = 0, amax_lo = 1e300, amax_hi = 0, amin_lo = 1e300;
  std::printf("%s (density %g kg/m^3): %zu templates\n", m.name.c_str(), m.density,
              lib.templates.size());
  std::printf("  %-24s %3s %8s %10s %10s %10s %10s %6s %9s %9s\n", "name", "n", "w/mm", "mass/kg",
              "+-", "Amin/m2", "Amax/m2", "phi", "dV/V", "dA/A");
  for (const auto& t : lib.templates) {
    const MassProperties p = ComputeMassProperties(t, lib.density, DefaultMassPropertiesConfig());
    const ShapeData s = ShapeData::Compute(t, p.volume, p.volume_error, DefaultShapeDataConfig());
    std::printf("  %-24s %3d %8.4f %10.4g %10.2g %10.4g %10.4g %6.3f %9.2g %9.2g\n", t.name.c_str(),
                t.sphere_count(), s.smallest_dimension() * 1e3, p.mass, p.mass_error,
                s.projection_area_min(), s.projection_area_max(), s.sphericity(),
                p.volume_error / p.volume, s.max_relative_projection_error());
    mass_lo = std::min(mass_lo, p.mass);
    mass_hi = std::max(mass_hi, p.mass);
    amax_lo = std::min(amax_lo, s.projection_area_max());
    amax_hi = std::max(amax_hi, s.projection_area_max());
    amin_lo = std::min(amin_lo, s.projection_area_min());
  }
  std::printf("  mass      %.3g .. %.3g kg   (Tab. 3: %.3g .. %.3g)\n", mass_lo, mass_hi,
              m.mass_min, m.mass_max);
  std::printf("  A_perp,max %.3g .. %.3g m^2 (Tab. 3: %.3g .. %.3g); smallest A_perp,min %.3g\n",
              amax_lo, amax_hi, m.area_min, m.area_max, amin_lo);
}

}  // namespace

int main(int argc, char** argv) {
  ClumpGeneratorConfig config = DefaultClumpGeneratorConfig();
  std::string out = "data/clumps";
  bool report = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seed" && i + 1 < argc) {
      char* end = nullptr;
      config.seed = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0') return Usage();
    } else if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--report") {
      report = true;
    } else if (arg == "--version") {
      std::printf("%s\n", sorter::engine::VersionLine("sorter-clump-library").c_str());
      return 0;
    } else {
      return Usage();
    }
  }
  for (const ClumpMaterialTarget& m : SeedClumpMaterials()) {
    ClumpLibrary lib;
    if (std::string e = GenerateClumpLibrary(m, config, &lib); !e.empty()) {
      std::fprintf(stderr, "sorter-clump-library: %s\n", e.c_str());
      return 1;
    }
    const std::string path = out + "/" + ClumpLibraryFileName(m.name);
    std::ofstream file(path, std::ios::binary);
    file << FormatClumpLibrary(lib);
    if (!file.good()) {
      std::fprintf(stderr, "sorter-clump-library: cannot write %s\n", path.c_str());
      return 1;
    }
    std::printf("wrote %s (%zu templates)\n", path.c_str(), lib.templates.size());
    if (report) Report(m, lib);
  }
  return 0;
}
