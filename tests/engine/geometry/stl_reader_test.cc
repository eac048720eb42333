#include "engine/geometry/stl_reader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "test_meshes.h"

namespace sorter::engine::geometry {
namespace {

using Eigen::Vector3d;

std::string Ascii(const TriangleSoup& soup) {
  std::ostringstream s;
  s.precision(17);
  s << "solid cube exported by a test\n";
  for (const auto& t : soup) {
    s << "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : t) s << "      vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid cube\n";
  return s.str();
}

std::string Binary(const TriangleSoup& soup, const std::string& header = "binary test cube") {
  std::string b(80, '\0');
  std::memcpy(b.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  const auto n = static_cast<std::uint32_t>(soup.size());
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : soup) {
    float rec[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) rec[3 + 3 * k + i] = static_cast<float>(t[k][i]);
    b.append(reinterpret_cast<const char*>(rec), sizeof rec);
    b.append(2, '\0');
  }
  return b;
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& bytes) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("sorter_geometry_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                     "_" + name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

StlReadOptions Closed() {
  StlReadOptions o = DefaultStlReadOptions();
  o.mesh.require_closed = true;
  return o;
}

void ExpectUnitCube(const TriangleMesh& m, double side = 1.0) {
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_TRUE(m.closed());
  EXPECT_EQ(m.bounds.min, Vector3d::Zero());
  EXPECT_NEAR((m.bounds.max - Vector3d::Constant(side)).norm(), 0.0, 1e-12);
  const Vector3d centre = Vector3d::Constant(0.5 * side);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_GT(m.normals[t].dot(m.vertices[m.triangles[t][0]] - centre), 0.0) << "triangle " << t << " faces inward";
  }
}

TEST(StlReader, AsciiCubeLoadsWeldedAndClosed) {
  const auto path = WriteTemp("ascii_cube.stl", Ascii(testing::CubeSoup()));
  TriangleMesh m;
  const Status s = ReadStlFile(path, Closed(), {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ExpectUnitCube(m);
  std::filesystem::remove(path);
}

TEST(StlReader, BinaryCubeLoadsWeldedAndClosed) {
  const auto path = WriteTemp("binary_cube.stl", Binary(testing::CubeSoup()));
  TriangleMesh m;
  const Status s = ReadStlFile(path, Closed(), {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ExpectUnitCube(m);
  std::filesystem::remove(path);
}

TEST(StlReader, BinaryWhoseHeaderSaysSolidIsStillBinary) {
  TriangleMesh m;
  const Status s = ParseStl(Binary(testing::CubeSoup(), "solid cube"), "mem", Closed(), {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ExpectUnitCube(m);
}

TEST(StlReader, MillimetreScale) {
  StlReadOptions o = Closed();
  o.scale = 1e-3;
  TriangleMesh m;
  const Status s = ParseStl(Ascii(testing::CubeSoup(1000.0)), "mm", o, {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ExpectUnitCube(m, 1.0);
}

TEST(StlReader, WeldingJoinsCornersThatDifferByRounding) {
  TriangleSoup soup = testing::CubeSoup();
  soup[3][1] += Vector3d(2e-8, -3e-8, 1e-8);
  TriangleMesh m;
  const Status s = ParseStl(Ascii(soup), "mem", Closed(), {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.vertices.size(), 8u);
}

TEST(StlReader, OpenCubeIsRefusedWhenClosureIsRequired) {
  TriangleSoup soup = testing::CubeSoup();
  soup.erase(soup.begin() + 4);
  TriangleMesh m;
  Status s = ParseStl(Ascii(soup), "open.stl", Closed(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("open"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("edge"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("triangle"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("3 open edge(s)"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("open.stl"), std::string::npos) << s.message;

  // Without the requirement it is a valid open surface.
  s = ParseStl(Ascii(soup), "open.stl", DefaultStlReadOptions(), {}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.open_edge_count, 3);
  EXPECT_FALSE(m.closed());
}

TEST(StlReader, DegenerateTriangleIsRefusedByIndex) {
  TriangleSoup soup = testing::CubeSoup();
  soup.push_back({Vector3d(0, 0, 0), Vector3d(0.5, 0.5, 0.5), Vector3d(1, 1, 1)});  // collinear
  TriangleMesh m;
  const Status s = ParseStl(Binary(soup), "mem", DefaultStlReadOptions(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("triangle 12 is degenerate"), std::string::npos) << s.message;
}

TEST(StlReader, NonFiniteCoordinateIsRefusedByIndex) {
  TriangleSoup soup = testing::CubeSoup();
  soup[7][2].y() = std::numeric_limits<double>::quiet_NaN();
  TriangleMesh m;
  Status s = ParseStl(Binary(soup), "mem", DefaultStlReadOptions(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("triangle 7"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("non-finite"), std::string::npos) << s.message;

  s = ParseStl(Ascii(soup), "mem", DefaultStlReadOptions(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("triangle 7"), std::string::npos) << s.message;
}

TEST(StlReader, TruncatedBinaryIsRefused) {
  std::string b = Binary(testing::CubeSoup());
  b.resize(b.size() - 10);
  const auto path = WriteTemp("truncated.stl", b);
  TriangleMesh m;
  const Status s = ReadStlFile(path, DefaultStlReadOptions(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kCorruption);
  EXPECT_NE(s.message.find("truncated"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("12 triangles"), std::string::npos) << s.message;
  EXPECT_TRUE(m.triangles.empty());
  std::filesystem::remove(path);
}

TEST(StlReader, BadAsciiTokenNamesTheLine) {
  std::string a = Ascii(testing::CubeSoup());
  a.replace(a.find("vertex"), 6, "vortex");
  TriangleMesh m;
  const Status s = ParseStl(a, "bad.stl", DefaultStlReadOptions(), {}, &m);
  ASSERT_EQ(s.code, StatusCode::kCorruption);
  EXPECT_NE(s.message.find("bad.stl line 4"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("vortex"), std::string::npos) << s.message;
}

TEST(StlReader, MissingFileIsNotFound) {
  TriangleMesh m;
  const Status s =
      ReadStlFile(std::filesystem::temp_directory_path() / "sorter_no_such_file.stl", DefaultStlReadOptions(), {}, &m);
  EXPECT_EQ(s.code, StatusCode::kNotFound);
}

}  // namespace
}  // namespace sorter::engine::geometry
