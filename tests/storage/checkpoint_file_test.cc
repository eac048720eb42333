// Checkpoint files (storage/checkpoint_file.h): a bit-exact round trip of the state and its
// attributes, the layout read back with the raw HDF5 C API, replacement that never leaves a
// mix, what a crash before the rename leaves (the previous checkpoint intact), and damaged
// files refused instead of resumed.
#include "storage/checkpoint_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

std::string Bytes(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

CheckpointInfo Info(int attempt, double t) {
  CheckpointInfo i;
  i.job_id = "j0123456789abcdef";
  i.attempt = attempt;
  i.simulated_time = t;
  i.engine_version = "0.1.0";
  i.state_format_version = 1;
  return i;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CheckpointFile, RoundTripIsBitExactWithItsAttributes) {
  test_util::TempDir dir;
  const std::string path = dir.File("j1.h5");
  const std::string state = Bytes(3 << 20, 7) + std::string("\0\0\xff", 3);  // 3 MiB, NULs and 0xff included
  ASSERT_TRUE(WriteCheckpointFile(path, Info(2, 0.75), state).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  CheckpointInfo info;
  std::string back;
  const Status s = ReadCheckpointFile(path, &info, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_TRUE(back == state);
  EXPECT_EQ(info.job_id, "j0123456789abcdef");
  EXPECT_EQ(info.attempt, 2);
  EXPECT_EQ(info.simulated_time, 0.75);
  EXPECT_EQ(info.engine_version, "0.1.0");
  EXPECT_EQ(info.state_format_version, 1);
  EXPECT_EQ(info.size, state.size());
  EXPECT_EQ(info.checksum, CheckpointChecksum(state));

  CheckpointInfo only;
  ASSERT_TRUE(ReadCheckpointInfo(path, &only).ok());
  EXPECT_EQ(only.checksum, info.checksum);
  EXPECT_EQ(only.size, info.size);
}

TEST(CheckpointFile, LayoutIsOneUint8DatasetWithAttributes) {
  test_util::TempDir dir;
  const std::string path = dir.File("j1.h5");
  const std::string state = Bytes(1000, 3);
  ASSERT_TRUE(WriteCheckpointFile(path, Info(1, 0.5), state).ok());
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "/state", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t t = H5Dget_type(d);
  EXPECT_TRUE(H5Tequal(t, H5T_STD_U8LE) > 0);
  const hid_t sp = H5Dget_space(d);
  hsize_t n = 0;
  EXPECT_EQ(H5Sget_simple_extent_ndims(sp), 1);
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  EXPECT_EQ(n, 1000u);
  for (const char* a : {"format", "format_version", "job_id", "attempt", "simulated_time", "engine_version",
                        "state_format_version", "checksum", "size"}) {
    EXPECT_GT(H5Aexists(f, a), 0) << a;
  }
  H5Sclose(sp);
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
}

TEST(CheckpointFile, ReplacingKeepsEitherTheOldOrTheNewCompleteFile) {
  test_util::TempDir dir;
  const std::string path = dir.File("j1.h5");
  const std::string first = Bytes(5000, 1), second = Bytes(7000, 2);
  ASSERT_TRUE(WriteCheckpointFile(path, Info(1, 0.25), first).ok());

  // A crash of the writer before its rename: a partial .tmp beside the checkpoint.
  {
    std::ofstream tmp(path + ".tmp", std::ios::binary);
    tmp << "HDF5 header, then nothing: a writer killed mid-write";
  }
  CheckpointInfo info;
  std::string back;
  ASSERT_TRUE(ReadCheckpointFile(path, &info, &back).ok());
  EXPECT_TRUE(back == first) << "the previous checkpoint is intact";
  EXPECT_EQ(info.simulated_time, 0.25);

  // The next writer truncates the stale .tmp and replaces the checkpoint whole.
  ASSERT_TRUE(WriteCheckpointFile(path, Info(1, 0.5), second).ok());
  ASSERT_TRUE(ReadCheckpointFile(path, &info, &back).ok());
  EXPECT_TRUE(back == second);
  EXPECT_EQ(info.simulated_time, 0.5);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  // A write that cannot happen (no such folder) changes nothing and leaves no file.
  EXPECT_FALSE(WriteCheckpointFile(dir.File("missing/j1.h5"), Info(1, 1.0), second).ok());
  EXPECT_FALSE(std::filesystem::exists(dir.File("missing")));
}

TEST(CheckpointFile, DamagedOrForeignFilesAreRefused) {
  test_util::TempDir dir;
  const std::string path = dir.File("j1.h5");
  CheckpointInfo none;
  EXPECT_EQ(ReadCheckpointInfo(path, &none).code(), Status::Code::kNotFound);

  // One byte of the state flipped on disk: the checksum catches it.
  std::string state = Bytes(20000, 9);
  const std::string marker = "MARKER-IN-THE-MIDDLE";
  state.replace(10000, marker.size(), marker);
  ASSERT_TRUE(WriteCheckpointFile(path, Info(1, 0.5), state).ok());
  std::string raw = ReadAll(path);
  const size_t at = raw.find(marker);
  ASSERT_NE(at, std::string::npos) << "contiguous layout: the bytes are stored as they are";
  raw[at + 3] ^= 0x01;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << raw;
  }
  CheckpointInfo info;
  std::string back;
  Status s = ReadCheckpointFile(path, &info, &back);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
  EXPECT_NE(s.message().find("checksum"), std::string::npos) << s.ToString();

  // Not HDF5 at all, and HDF5 that is not a checkpoint.
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "plain text";
  }
  EXPECT_EQ(ReadCheckpointFile(path, &info, &back).code(), Status::Code::kCorruption);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Fclose(f);
  s = ReadCheckpointFile(path, &info, &back);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
}

}  // namespace
}  // namespace sorter::storage
