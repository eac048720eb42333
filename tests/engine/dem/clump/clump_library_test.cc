// The checked-in clump libraries (data/clumps/): they load and validate, have 3..5 shapes
// per size class, fall inside the seed's Tab. 3 ranges with the coverage recorded below,
// and are exactly what the generator produces with its default seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/dem/clump/clump_generator.h"
#include "engine/dem/clump/clump_library_io.h"
#include "engine/dem/clump/mass_properties.h"
#include "engine/dem/clump/shape_data.h"

namespace sorter::engine {
namespace {

std::string PathOf(const std::string& material) {
  return std::string(SORTER_DATA_DIR) + "/clumps/" + ClumpLibraryFileName(material);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Achieved coverage (the numbers the report quotes), recorded from the library: mass and
// largest projection area (the resting-on-belt projection), min and max over templates.
struct Coverage {
  double mass_lo, mass_hi, area_lo, area_hi;
};
const std::map<std::string, Coverage> kRecorded = {
    {"sand_lime_brick", {1.03e-4, 3.71e-4, 1.88e-5, 4.87e-5}},
    {"brick", {7.96e-5, 6.61e-4, 1.48e-5, 8.34e-5}},
};

TEST(ClumpLibrary, CheckedInLibrariesLoadValidateAndSpanTab3) {
  for (const ClumpMaterialTarget& m : SeedClumpMaterials()) {
    SCOPED_TRACE(m.name);
    ClumpLibrary lib;
    ASSERT_EQ(LoadClumpLibraryFile(PathOf(m.name), &lib), "");
    EXPECT_EQ(lib.material, m.name);
    EXPECT_EQ(lib.density, m.density);
    std::map<double, int> per_class;
    for (std::size_t i = 0; i < lib.templates.size(); ++i) {
      EXPECT_EQ(ValidateClumpTemplate(lib.templates[i]), "");
      const int n = lib.templates[i].sphere_count();
      EXPECT_GE(n, 3);
      EXPECT_LE(n, 12);
      ++per_class[lib.size_class[i].lower];
    }
    EXPECT_EQ(per_class.size(), 4u);
    for (const auto& [lower, count] : per_class) {
      EXPECT_GE(count, 3) << lower;
      EXPECT_LE(count, 5) << lower;
    }
    // Modest resolutions: sampling errors ~1e-3 relative, far inside the 2 % margin the
    // generator keeps and the 3 % tolerance on the recorded coverage.
    MassPropertiesConfig mc = DefaultMassPropertiesConfig();
    mc.cells_per_axis = 40;
    mc.replicas = 2;
    const DirectionTable table = DirectionTable::Icosphere(2);
    Coverage c{1e300, 0, 1e300, 0};
    for (const ClumpTemplate& t : lib.templates) {
      const double mass = ComputeMassProperties(t, lib.density, mc).mass;
      const ProjectionAreas a = ComputeProjectionAreas(t, table, 48, 1, 0);
      const double a_max = *std::max_element(a.area.begin(), a.area.end());
      EXPECT_GE(mass, m.mass_min) << t.name;
      EXPECT_LE(mass, m.mass_max) << t.name;
      EXPECT_GE(a_max, m.area_min) << t.name;
      EXPECT_LE(a_max, m.area_max) << t.name;
      c = {std::min(c.mass_lo, mass), std::max(c.mass_hi, mass), std::min(c.area_lo, a_max),
           std::max(c.area_hi, a_max)};
    }
    const Coverage& r = kRecorded.at(m.name);
    EXPECT_NEAR(c.mass_lo / r.mass_lo, 1.0, 0.03);
    EXPECT_NEAR(c.mass_hi / r.mass_hi, 1.0, 0.03);
    EXPECT_NEAR(c.area_lo / r.area_lo, 1.0, 0.03);
    EXPECT_NEAR(c.area_hi / r.area_hi, 1.0, 0.03);
  }
}

TEST(ClumpLibrary, DefaultSeedRegeneratesTheCheckedInFilesByteForByte) {
  for (const ClumpMaterialTarget& m : SeedClumpMaterials()) {
    SCOPED_TRACE(m.name);
    ClumpLibrary lib;
    ASSERT_EQ(GenerateClumpLibrary(m, DefaultClumpGeneratorConfig(), &lib), "");
    EXPECT_TRUE(FormatClumpLibrary(lib) == ReadFile(PathOf(m.name)))
        << "regenerate with: sorter-clump-library --out data/clumps";
  }
}

TEST(ClumpLibrary, WrittenLibraryReadsBackUnchanged) {
  ClumpLibrary lib;
  ASSERT_EQ(LoadClumpLibraryFile(PathOf("brick"), &lib), "");
  ClumpLibrary again;
  ASSERT_EQ(ParseClumpLibrary(FormatClumpLibrary(lib), &again), "");
  ASSERT_EQ(again.templates.size(), lib.templates.size());
  for (std::size_t i = 0; i < lib.templates.size(); ++i) {
    EXPECT_EQ(again.templates[i].offsets, lib.templates[i].offsets);
    EXPECT_EQ(again.templates[i].radii, lib.templates[i].radii);
  }
}

const char* kHeader = "sorter-clump-library 1\nmaterial brick 2541\n";

TEST(ClumpLibrary, RefusesATemplateOutsideTheSieveRangeNamingIt) {
  ClumpLibrary lib;
  // A 3 mm ball claimed to be in the 3.5..4.0 mm class.
  std::string e = ParseClumpLibrary(
      std::string(kHeader) + "clump tiny_ball 3.5 4.0 1\nsphere 0 0 0 1.5\n", &lib);
  EXPECT_NE(e.find("'tiny_ball'"), std::string::npos) << e;
  EXPECT_NE(e.find("smallest dimension"), std::string::npos) << e;
  // A class outside 3.5..5.65 mm.
  e = ParseClumpLibrary(std::string(kHeader) + "clump big_ball 5.65 6.5 1\nsphere 0 0 0 3.0\n", &lib);
  EXPECT_NE(e.find("'big_ball'"), std::string::npos) << e;
  EXPECT_NE(e.find("sieve range"), std::string::npos) << e;
}

TEST(ClumpLibrary, RefusesTwentyOneSpheresAndAZeroRadius) {
  ClumpLibrary lib;
  std::string text = std::string(kHeader) + "clump crowd 3.5 4.0 21\n";
  for (int i = 0; i < 21; ++i) text += "sphere 0 0 0 1.8\n";
  std::string e = ParseClumpLibrary(text, &lib);
  EXPECT_NE(e.find("'crowd'"), std::string::npos) << e;
  EXPECT_NE(e.find("21 spheres"), std::string::npos) << e;
  e = ParseClumpLibrary(std::string(kHeader) +
                            "clump flat 3.5 4.0 2\nsphere 0 0 0 1.8\nsphere 1 0 0 0\n",
                        &lib);
  EXPECT_NE(e.find("'flat'"), std::string::npos) << e;
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
}

TEST(ClumpLibrary, ReportsSyntaxErrorsWithTheLine) {
  ClumpLibrary lib;
  EXPECT_NE(ParseClumpLibrary("", &lib), "");
  EXPECT_NE(ParseClumpLibrary(std::string(kHeader) + "clump a 3.5 4.0 1\nsphere 0 0 x 1.8\n", &lib)
                .find("line 4"),
            std::string::npos);
  EXPECT_NE(LoadClumpLibraryFile("/nonexistent/x.clumps", &lib).find("cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace sorter::engine
