// The CSV importer on small hand-written Fluent and OpenFOAM exports: header detection,
// scattered order, the axis transform and scale, the extrusion of a cut plane, and errors
// that name the line and the column.
#include "engine/fluid/csv_field_import.h"

#include <gtest/gtest.h>

#include <string>

namespace sorter::engine::fluid {
namespace {

// u = (100 + 1000 x, 2 y, -3 z) on the 2 x 2 x 2 grid x in {0, 0.1}, y in {-0.0025, 0.0025},
// z in {-0.01, 0.01}, written in a shuffled order as Fluent does (by node number).
constexpr const char* kFluent =
    "    nodenumber,  x-coordinate,  y-coordinate,  z-coordinate,   x-velocity,   y-velocity,   z-velocity\n"
    "             1, 1.000000000E-01, 2.500000000E-03, 1.000000000E-02, 2.000000000E+02, 5.000000000E-03,-3.000000000E-02\n"
    "             2, 0.000000000E+00,-2.500000000E-03,-1.000000000E-02, 1.000000000E+02,-5.000000000E-03, 3.000000000E-02\n"
    "             3, 1.000000000E-01,-2.500000000E-03, 1.000000000E-02, 2.000000000E+02,-5.000000000E-03,-3.000000000E-02\n"
    "             4, 0.000000000E+00, 2.500000000E-03, 1.000000000E-02, 1.000000000E+02, 5.000000000E-03,-3.000000000E-02\n"
    "\n"
    "             5, 1.000000000E-01, 2.500000000E-03,-1.000000000E-02, 2.000000000E+02, 5.000000000E-03, 3.000000000E-02\n"
    "             6, 0.000000000E+00,-2.500000000E-03, 1.000000000E-02, 1.000000000E+02,-5.000000000E-03,-3.000000000E-02\n"
    "             7, 1.000000000E-01,-2.500000000E-03,-1.000000000E-02, 2.000000000E+02,-5.000000000E-03, 3.000000000E-02\n"
    "             8, 0.000000000E+00, 2.500000000E-03,-1.000000000E-02, 1.000000000E+02, 5.000000000E-03, 3.000000000E-02\n";

Eigen::Vector3d Expected(double x, double y, double z) { return {100.0 + 1000.0 * x, 2.0 * y, -3.0 * z}; }

TEST(ImportCsvField, ReadsAFluentExportInAnyOrder) {
  std::shared_ptr<const GridField> field;
  CsvFieldImportReport report;
  const EngineError e = ImportCsvField(std::string_view(kFluent), CsvFieldImportOptions{}, &field, &report);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(report.format, CsvFieldFormat::kFluent);
  EXPECT_EQ(report.points, 8);
  EXPECT_FALSE(report.extruded);
  EXPECT_EQ(field->data().x, (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(field->data().y, (std::vector<double>{-0.0025, 0.0025}));
  EXPECT_EQ(field->data().z, (std::vector<double>{-0.01, 0.01}));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d expected = Expected(field->data().x[i], field->data().y[j], field->data().z[k]);
        EXPECT_LT((field->NodeVelocity(i, j, k) - expected).norm(), 1e-12) << i << j << k;
      }
  // The field is linear, so the interpolation in between is exact too.
  Eigen::Vector3d u;
  ASSERT_TRUE(field->Velocity({0.03, 0.001, -0.004}, &u));
  EXPECT_LT((u - Expected(0.03, 0.001, -0.004)).norm(), 1e-12);
}

TEST(ImportCsvField, ReadsOpenFoamAndParaViewHeaders) {
  // The same 8 points, OpenFOAM sample style (x,y,z,U_0..) and ParaView style (quoted
  // "U:0", "Points:0", vector first, \r\n endings, extra columns).
  std::string foam = "x,y,z,U_0,U_1,U_2\n";
  std::string paraview = "\"U:0\",\"U:1\",\"U:2\",\"p\",\"Points:0\",\"Points:1\",\"Points:2\"\r\n";
  for (double x : {0.0, 0.1})
    for (double y : {-0.0025, 0.0025})
      for (double z : {-0.01, 0.01}) {
        const Eigen::Vector3d u = Expected(x, y, z);
        char line[256];
        std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", x, y, z, u.x(), u.y(), u.z());
        foam += line;
        std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,0,%.10g,%.10g,%.10g\r\n", u.x(), u.y(), u.z(), x, y, z);
        paraview += line;
      }
  for (const std::string& text : {foam, paraview}) {
    std::shared_ptr<const GridField> field;
    CsvFieldImportReport report;
    CsvFieldImportOptions options;
    options.format = CsvFieldFormat::kOpenFoam;
    const EngineError e = ImportCsvField(std::string_view(text), options, &field, &report);
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_EQ(report.format, CsvFieldFormat::kOpenFoam);
    Eigen::Vector3d u;
    ASSERT_TRUE(field->Velocity({0.07, -0.002, 0.009}, &u));
    EXPECT_LT((u - Expected(0.07, -0.002, 0.009)).norm(), 1e-9);
  }
}

TEST(ImportCsvField, ScalesMillimetresAndTurnsTheJetAxis) {
  // The CFD mesh in mm with the jet blowing along -z (down), the bar along y, the nozzle
  // centre at (5, 0, 20) mm. In the nozzle frame a = -z, y = y, n = a x y = +x.
  std::string text = "x,y,z,U_0,U_1,U_2\n";
  for (double x : {0.0, 10.0})
    for (double y : {-2.5, 2.5})
      for (double z : {20.0, -80.0}) {
        char line[256];
        // Air speed along -z: 50 m/s at the outlet plane, 10 at 100 mm; 1 m/s along x.
        const double w = z == 20.0 ? -50.0 : -10.0;
        std::snprintf(line, sizeof line, "%g,%g,%g,1,0,%g\n", x, y, z, w);
        text += line;
      }
  CsvFieldImportOptions options;
  options.scale = 1e-3;
  options.jet_axis = CsvAxis::kMinusZ;
  options.origin = Eigen::Vector3d(5.0, 0.0, 20.0);
  std::shared_ptr<const GridField> field;
  const EngineError e = ImportCsvField(std::string_view(text), options, &field);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(field->data().x, (std::vector<double>{0.0, 0.1}));     // s = -(z - 20 mm)
  EXPECT_EQ(field->data().y, (std::vector<double>{-0.0025, 0.0025}));
  EXPECT_EQ(field->data().z, (std::vector<double>{-0.005, 0.005}));  // n = x - 5 mm
  // At the outlet plane the air blows along +a at 50 m/s; the 1 m/s along CSV x is along n.
  EXPECT_EQ(field->NodeVelocity(0, 0, 0), Eigen::Vector3d(50.0, 0.0, 1.0));
  EXPECT_EQ(field->NodeVelocity(1, 1, 1), Eigen::Vector3d(10.0, 0.0, 1.0));
}

TEST(ImportCsvField, ExtrudesACutPlaneAcrossTheSlab) {
  // A plane at y = 0.4 mm (the symmetry plane, slightly off), 3 x 2 points in x-z.
  const char* text =
      "x-coordinate,y-coordinate,z-coordinate,x-velocity,y-velocity,z-velocity\n"
      "0.00,0.0004,-0.01,300,0,0\n"
      "0.05,0.0004,-0.01,80,0,1\n"
      "0.10,0.0004,-0.01,40,0,2\n"
      "0.00,0.0004, 0.01,290,0,0\n"
      "0.05,0.0004, 0.01,70,0,-1\n"
      "0.10,0.0004, 0.01,30,0,-2\n";
  CsvFieldImportOptions options;
  options.slab_width = 5e-3;
  std::shared_ptr<const GridField> field;
  CsvFieldImportReport report;
  const EngineError e = ImportCsvField(std::string_view(text), options, &field, &report);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_TRUE(report.extruded);
  EXPECT_EQ(field->data().y, (std::vector<double>{-0.0025, 0.0025}));
  // Uniform across the slab: the plane's values at every y.
  for (double y : {-0.0025, -0.001, 0.0, 0.0025}) {
    Eigen::Vector3d u;
    ASSERT_TRUE(field->Velocity({0.05, y, 0.01}, &u));
    // Blending two equal values in y rounds by at most an ulp.
    EXPECT_LT((u - Eigen::Vector3d(70.0, 0.0, -1.0)).norm(), 1e-13);
  }
  Eigen::Vector3d u;
  EXPECT_FALSE(field->Velocity({0.05, 0.0026, 0.0}, &u));
}

EngineError Import(const std::string& text, CsvFieldImportOptions options = {}) {
  std::shared_ptr<const GridField> field;
  return ImportCsvField(std::string_view(text), options, &field);
}

const std::string kHeader = "x,y,z,U_0,U_1,U_2\n";

TEST(ImportCsvField, ErrorsNameTheLineAndTheColumn) {
  EXPECT_EQ(Import(kHeader + "0,0,0,1,2,3\n0,abc,0,1,2,3\n").message,
            "csv line 3, column 2 (\"y\"): \"abc\" is not a number");
  EXPECT_EQ(Import("# exported by hand\n" + kHeader + "0,0,0,1,2,3\n0,0,1,1,2\n").message,
            "csv line 4: 5 fields, the header has 6");
  EXPECT_EQ(Import(kHeader + "0,0,0,1,nan,3\n").message, "csv line 2, column 5 (\"U_1\"): \"nan\" is not finite");
  CsvFieldImportOptions fluent;
  fluent.format = CsvFieldFormat::kFluent;
  EXPECT_EQ(Import("x-coordinate, y-coordinate, z-coordinate, x-velocity, z-velocity\n", fluent).message,
            "csv line 1 (header): no column \"y-velocity\" (fluent format); the header has \"x-coordinate\", "
            "\"y-coordinate\", \"z-coordinate\", \"x-velocity\", \"z-velocity\"");
  EXPECT_NE(Import("a,b,c\n1,2,3\n").message.find("csv line 1 (header): neither Fluent columns"), std::string::npos);
  EXPECT_EQ(Import("").message, "csv: no header line (the file is empty)");
  EXPECT_EQ(Import(kHeader).message, "csv: a header but no data lines");
}

TEST(ImportCsvField, RefusesPointsOffAGrid) {
  // Five points cannot fill the 2 x 2 x 2 grid their coordinates span.
  const std::string twice = kHeader + "0,0,0,1,0,0\n1,0,0,1,0,0\n0,1,0,1,0,0\n0,0,1,1,0,0\n0,0,0,2,0,0\n";
  const EngineError dup = Import(twice);
  EXPECT_NE(dup.message.find("do not lie on a rectilinear grid"), std::string::npos) << dup.message;
  // 8 points with one moved off its node: 3 distinct x values, so 12 nodes are needed.
  std::string moved = kHeader;
  for (int i = 0; i < 8; ++i) {
    const double x = i & 1, y = (i >> 1) & 1, z = (i >> 2) & 1;
    moved += std::to_string(i == 5 ? 0.5 : x) + "," + std::to_string(y) + "," + std::to_string(z) + ",1,0,0\n";
  }
  EXPECT_NE(Import(moved).message.find("they have 3 x 2 x 2 distinct coordinates"), std::string::npos)
      << Import(moved).message;
  // A plane normal to the jet axis cannot be extruded across the slab.
  const std::string cross_section = kHeader + "0,0,0,1,0,0\n0,1,0,1,0,0\n0,0,1,1,0,0\n0,1,1,1,0,0\n";
  EXPECT_NE(Import(cross_section).message.find("plane normal to the nozzle's a axis"), std::string::npos)
      << Import(cross_section).message;
}

TEST(ImportCsvField, DuplicateNodeNamesBothLines) {
  // 2 x 2 x 2 distinct values, 8 points, but (1,1,1) missing and (0,0,0) twice.
  std::string text = kHeader;
  for (int i = 0; i < 7; ++i)
    text += std::to_string(i & 1) + "," + std::to_string((i >> 1) & 1) + "," + std::to_string((i >> 2) & 1) +
            ",1,0,0\n";
  text += "0,0,0,1,0,0\n";  // line 9
  // Still 2 distinct values per axis (x = 1 occurs), so the count matches and the clash shows.
  EXPECT_EQ(Import(text).message, "csv: field points: lines 2 and 9 fall on the same grid node (0, 0, 0) within 1e-06 m");
}

TEST(ImportCsvField, RefusesBadOptions) {
  CsvFieldImportOptions o;
  o.scale = 0.0;
  EXPECT_EQ(Import(kHeader, o).message, "csv_import.scale: must be > 0");
  o = CsvFieldImportOptions{};
  o.jet_axis = CsvAxis::kY;
  o.across_axis = CsvAxis::kMinusY;
  EXPECT_EQ(Import(kHeader, o).message, "csv_import.across_axis: -y is parallel to the jet axis y");
}

TEST(CsvAxisNames, RoundTrip) {
  for (CsvAxis a : {CsvAxis::kX, CsvAxis::kY, CsvAxis::kZ, CsvAxis::kMinusX, CsvAxis::kMinusY, CsvAxis::kMinusZ}) {
    CsvAxis back;
    ASSERT_TRUE(ParseCsvAxis(CsvAxisName(a), &back));
    EXPECT_EQ(back, a);
  }
  CsvAxis z;
  EXPECT_TRUE(ParseCsvAxis("+z", &z));
  EXPECT_EQ(z, CsvAxis::kZ);
  EXPECT_FALSE(ParseCsvAxis("w", &z));
  CsvFieldFormat f;
  EXPECT_TRUE(ParseCsvFieldFormat("openfoam", &f));
  EXPECT_EQ(f, CsvFieldFormat::kOpenFoam);
  EXPECT_FALSE(ParseCsvFieldFormat("Fluent", &f));
}

}  // namespace
}  // namespace sorter::engine::fluid
