// Grid air-field files: a bit-exact round trip, the documented layout read with the raw
// HDF5 C API, and the refusals (wrong sizes, foreign units, missing file).
#include "storage/grid_field_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

GridFieldRecord Record() {
  GridFieldRecord r;
  r.x = {0.0, 0.01, 0.035, 0.1};
  r.y = {-0.0025, 0.0025};
  r.z = {-0.02, -1.0 / 3.0 * 1e-2, 0.02};
  // Values whose last bits matter: a bit-exact round trip keeps all of them.
  for (size_t i = 0; i < 3 * r.x.size() * r.y.size() * r.z.size(); ++i)
    r.u.push_back(std::sqrt(static_cast<double>(i) + 0.1) * (i % 2 ? -1.0 : 1.0) * 97.0 / 3.0);
  r.u[7] = std::numeric_limits<double>::denorm_min();
  r.u[8] = -0.0;
  r.source = "Fluent 2023 R1, case nozzle_v3, plane y=0 (µ-test)";
  return r;
}

TEST(GridFieldFile, RoundTripIsBitExact) {
  test_util::TempDir dir;
  const std::string path = dir.File("field.h5");
  const GridFieldRecord in = Record();
  ASSERT_TRUE(WriteGridFieldFile(path, in).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  GridFieldRecord out;
  const Status s = ReadGridFieldFile(path, &out);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(out.x.size(), in.x.size());
  ASSERT_EQ(out.u.size(), in.u.size());
  EXPECT_EQ(std::memcmp(out.x.data(), in.x.data(), in.x.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(out.y.data(), in.y.data(), in.y.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(out.z.data(), in.z.data(), in.z.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(out.u.data(), in.u.data(), in.u.size() * sizeof(double)), 0);
  EXPECT_EQ(out.source, in.source);
}

TEST(GridFieldFile, LayoutIsTheDocumentedOne) {
  test_util::TempDir dir;
  const std::string path = dir.File("field.h5");
  const GridFieldRecord in = Record();
  ASSERT_TRUE(WriteGridFieldFile(path, in).ok());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t u = H5Dopen2(file, "/grid/u", H5P_DEFAULT);
  ASSERT_GE(u, 0);
  const hid_t space = H5Dget_space(u);
  hsize_t dims[4] = {};
  ASSERT_EQ(H5Sget_simple_extent_ndims(space), 4);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], 4u);
  EXPECT_EQ(dims[1], 2u);
  EXPECT_EQ(dims[2], 3u);
  EXPECT_EQ(dims[3], 3u);
  // Element (i, j, k, c) = (2, 1, 0, 2) sits at 3 ((i ny + j) nz + k) + c.
  std::vector<double> all(in.u.size());
  ASSERT_GE(H5Dread(u, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()), 0);
  EXPECT_EQ(all[3 * ((2 * 2 + 1) * 3 + 0) + 2], in.u[3 * ((2 * 2 + 1) * 3 + 0) + 2]);
  const hid_t type = H5Dget_type(u);
  EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(u);
  const hid_t grid = H5Gopen2(file, "/grid", H5P_DEFAULT);
  for (const char* name : {"units", "source", "format", "format_version", "frame"})
    EXPECT_GT(H5Aexists(grid, name), 0) << name;
  for (const char* name : {"x", "y", "z"}) {
    const hid_t set = H5Dopen2(grid, name, H5P_DEFAULT);
    EXPECT_GE(set, 0) << name;
    EXPECT_GT(H5Aexists(set, "units"), 0) << name;
    H5Dclose(set);
  }
  H5Gclose(grid);
  H5Fclose(file);
}

TEST(GridFieldFile, RefusesInconsistentRecordsAndForeignFiles) {
  test_util::TempDir dir;
  GridFieldRecord bad = Record();
  bad.u.pop_back();
  Status s = WriteGridFieldFile(dir.File("bad.h5"), bad);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "grid field: u has 71 values, needs 3 nx ny nz = 72");
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.h5")));

  GridFieldRecord out;
  EXPECT_EQ(ReadGridFieldFile(dir.File("missing.h5"), &out).code(), Status::Code::kNotFound);

  // A file in millimetres (as a user might write it by hand) is refused, not misread.
  const std::string path = dir.File("mm.h5");
  ASSERT_TRUE(WriteGridFieldFile(path, Record()).ok());
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t grid = H5Gopen2(file, "/grid", H5P_DEFAULT);
    H5Adelete(grid, "units");
    // Fixed-length, as h5py writes np.bytes_: the reader accepts either kind of string.
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 7);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(grid, "units", type, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, type, "mm, m/s");
    H5Aclose(attr);
    H5Sclose(scalar);
    H5Tclose(type);
    H5Gclose(grid);
    H5Fclose(file);
  }
  s = ReadGridFieldFile(path, &out);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("/grid@units is \"mm, m/s\""), std::string::npos) << s.ToString();
}

}  // namespace
}  // namespace sorter::storage
