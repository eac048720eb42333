// Snapshot files: frames written and read back (our reader and the raw HDF5 C API), the
// XDMF index checked against the file by an independent reader (Python's XML parser and
// h5py, tests/storage/check_xdmf.py), and copying the frames into a result file.
#include "storage/snapshot_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "storage/result_tables.h"
#include "tests/common/temp_dir.h"

namespace sorter::storage {
namespace {

SnapshotFrame Frame(double time, size_t n) {
  SnapshotFrame f;
  f.time = time;
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      f.centre.push_back(time + 0.001 * static_cast<double>(i) + k);
      f.velocity.push_back(-static_cast<double>(i) - 0.5 * k);
    }
    f.radius.push_back(0.002 + 1e-4 * static_cast<double>(i));
    f.clump_id.push_back(static_cast<uint32_t>(i / 2));
    f.material.push_back(static_cast<int32_t>(i % 2));
  }
  return f;
}

bool HavePythonH5py() { return std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0; }

TEST(SnapshotFileTest, FramesReadBack) {
  test_util::TempDir dir;
  const std::string path = dir.File("s.h5");
  {
    SnapshotFileWriter w;
    ASSERT_TRUE(w.Create(path, {"B", "SW"}).ok());
    ASSERT_TRUE(w.Append(Frame(0.0, 5)).ok());
    ASSERT_TRUE(w.Append(Frame(0.01, 7)).ok());
    ASSERT_TRUE(w.Append(Frame(0.02, 0)).ok());  // every clump gone: still a frame
    EXPECT_FALSE(std::filesystem::exists(path)) << "only the .tmp exists before Close";
    ASSERT_TRUE(w.Close().ok());
  }
  std::vector<SnapshotFrameInfo> frames;
  std::vector<std::string> materials;
  ASSERT_TRUE(ListSnapshotFrames(path, &frames, &materials).ok());
  EXPECT_EQ(materials, (std::vector<std::string>{"B", "SW"}));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].group, "/snapshots/frame_000001");
  EXPECT_EQ(frames[1].spheres, 7u);
  EXPECT_DOUBLE_EQ(frames[1].time, 0.01);
  SnapshotFrame back;
  ASSERT_TRUE(ReadSnapshotFrame(path, frames[1].group, &back).ok());
  const SnapshotFrame want = Frame(0.01, 7);
  EXPECT_EQ(back.centre, want.centre);
  EXPECT_EQ(back.velocity, want.velocity);
  EXPECT_EQ(back.radius, want.radius);
  EXPECT_EQ(back.clump_id, want.clump_id);
  EXPECT_EQ(back.material, want.material);

  // Independently of our reader: the centre dataset is 7 x 3 float64.
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "/snapshots/frame_000001/centre", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  EXPECT_EQ(H5Sget_simple_extent_ndims(s), 2);
  H5Sget_simple_extent_dims(s, dims, nullptr);
  EXPECT_EQ(dims[0], 7u);
  EXPECT_EQ(dims[1], 3u);
  double row[21];
  ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, row), 0);
  EXPECT_DOUBLE_EQ(row[3 * 2 + 1], 0.01 + 0.002 + 1);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
}

TEST(SnapshotFileTest, RefusesInconsistentFrames) {
  test_util::TempDir dir;
  SnapshotFileWriter w;
  ASSERT_TRUE(w.Create(dir.File("s.h5"), {"B"}).ok());
  SnapshotFrame f = Frame(0, 3);
  f.material[1] = 1;  // only one material
  EXPECT_EQ(w.Append(f).code(), Status::Code::kInvalidArgument);
  f = Frame(0, 3);
  f.radius.pop_back();
  EXPECT_EQ(w.Append(f).code(), Status::Code::kInvalidArgument);
}

TEST(SnapshotFileTest, AbandonedWriterLeavesNoFile) {
  test_util::TempDir dir;
  {
    SnapshotFileWriter w;
    ASSERT_TRUE(w.Create(dir.File("s.h5"), {"B", "SW"}).ok());
    ASSERT_TRUE(w.Append(Frame(0, 2)).ok());
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SnapshotFileTest, XdmfIndexNamesTheDatasets) {
  test_util::TempDir dir;
  const std::string path = dir.File("run.particles.h5");
  SnapshotFileWriter w;
  ASSERT_TRUE(w.Create(path, {"B", "SW"}).ok());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(w.Append(Frame(0.5 * i, 3 + i)).ok());
  ASSERT_TRUE(w.Close().ok());
  const std::string xdmf = dir.File("run.particles.xdmf");
  ASSERT_TRUE(WriteXdmfIndex(path, xdmf, "run.particles.h5").ok());
  std::ifstream in(xdmf);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("run.particles.h5:/snapshots/frame_000003/velocity"), std::string::npos);
  EXPECT_NE(text.str().find("NodesPerElement=\"6\""), std::string::npos);
  if (!HavePythonH5py()) GTEST_SKIP() << "no /usr/bin/python3 with h5py for the independent check";
  const std::string cmd = "/usr/bin/python3 " SORTER_TEST_SOURCE_DIR "/check_xdmf.py " + xdmf + " 4";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // A broken reference is caught by the checker (so the check above can fail).
  std::ofstream(xdmf, std::ios::trunc) << std::regex_replace(text.str(), std::regex("frame_000002/radius"), "frame_000002/nothing");
  EXPECT_NE(std::system((cmd + " >/dev/null").c_str()), 0);
}

// A sorting run's additions: per-frame labels and valve openings, the scene, the nozzle
// quads and the jet grid, fates added after the last frame, and the index's four top-level
// grids (ParaView reads it in tests/clients_paraview).
TEST(SnapshotFileTest, SortingSceneLabelsAndTheirIndex) {
  test_util::TempDir dir;
  const std::string path = dir.File("run.particles.h5");
  SnapshotFileWriter w;
  ASSERT_TRUE(w.Create(path, {"B", "SB"}).ok());
  for (int i = 0; i < 3; ++i) {
    SnapshotFrame f = Frame(0.1 * i, 4);
    f.particle_class = {0, 0, 1, 1};
    f.target_nozzle = {-1, -1, 5, 5};
    f.nozzle_open = {0.0, 0.5, 1.0};
    ASSERT_TRUE(w.Append(f).ok());
  }
  SnapshotScene scene;
  scene.parts = {"belt", "reject_container"};
  scene.quad_corners.assign(24, 0.0);
  scene.quad_part = {0, 1};
  scene.nozzle_corners.assign(36, 0.0);
  scene.jet_origin[0] = 0.01;
  scene.jet_spacing[0] = scene.jet_spacing[1] = scene.jet_spacing[2] = 0.002;
  scene.jet_dims[0] = 4, scene.jet_dims[1] = 3, scene.jet_dims[2] = 2;
  scene.jet_velocity.assign(3 * 24, 1.5f);
  SnapshotScene bad = scene;
  bad.quad_part = {0, 2};
  EXPECT_EQ(w.WriteScene(bad).code(), Status::Code::kInvalidArgument);
  ASSERT_TRUE(w.WriteScene(scene).ok());
  // Clump ids of Frame(): sphere i belongs to clump i / 2.
  ASSERT_TRUE(w.LabelFrames("fate", {"accept_container", "reject_container", "lost", "in_flight"}, {{0, 0}, {1, 1}}).ok());
  ASSERT_TRUE(w.Close().ok());

  std::vector<SnapshotFrameInfo> frames;
  ASSERT_TRUE(ListSnapshotFrames(path, &frames, nullptr).ok());
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].labels, (std::vector<std::string>{"particle_class", "target_nozzle", "fate"}));
  EXPECT_EQ(frames[2].nozzles, 3u);
  SnapshotFrame back;
  ASSERT_TRUE(ReadSnapshotFrame(path, frames[1].group, &back).ok());
  EXPECT_EQ(back.target_nozzle, (std::vector<int32_t>{-1, -1, 5, 5}));
  EXPECT_EQ(back.nozzle_open, (std::vector<double>{0.0, 0.5, 1.0}));
  SnapshotSceneInfo info;
  ASSERT_TRUE(ReadSnapshotSceneInfo(path, &info).ok());
  EXPECT_EQ(info.parts, scene.parts);
  EXPECT_EQ(info.quads, 2u);
  EXPECT_EQ(info.nozzles, 3u);
  EXPECT_EQ(info.jet_dims[0], 4);
  EXPECT_EQ(info.jet_dims[2], 2);
  EXPECT_DOUBLE_EQ(info.jet_origin[0], 0.01);

  const std::string xdmf = dir.File("run.particles.xdmf");
  ASSERT_TRUE(WriteXdmfIndex(path, xdmf, "run.particles.h5").ok());
  std::ifstream in(xdmf);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* want : {"<Grid Name=\"nozzles\" GridType=\"Collection\" CollectionType=\"Temporal\">", "<Grid Name=\"sorter\"", "run.particles.h5:/snapshots/frame_000002/fate",
                           "TopologyType=\"3DCoRectMesh\" Dimensions=\"2 3 4\"", "Dimensions=\"2 3 4 3\"",
                           "run.particles.h5:/snapshots/frame_000001/nozzle_open", "NumberOfElements=\"3\"",
                           "<Information Name=\"parts\" Value=\"belt,reject_container\"/>"}) {
    EXPECT_NE(text.str().find(want), std::string::npos) << want;
  }
}

TEST(SnapshotFileTest, PublishCopiesFramesIntoTheResultFile) {
  test_util::TempDir dir;
  const std::string snapshots = dir.File("run.particles.h5");
  SnapshotFileWriter w;
  ASSERT_TRUE(w.Create(snapshots, {"P"}).ok());
  SnapshotFrame f = Frame(0, 2);
  f.material = {0, 0};
  ASSERT_TRUE(w.Append(f).ok());
  ASSERT_TRUE(w.Close().ok());
  v1::Results results;
  results.mutable_scene()->set_steps(10);
  const std::string staged = dir.File("run.h5.staged"), final_path = dir.File("run.h5");
  ASSERT_TRUE(WriteResultFile(staged, "j0", "scene", "{}", results).ok());
  ASSERT_TRUE(PublishWithSnapshots(staged, snapshots, final_path).ok());
  EXPECT_FALSE(std::filesystem::exists(staged));
  v1::Results back;
  ASSERT_TRUE(ReadResultFile(final_path, &back).ok());
  EXPECT_EQ(back.scene().steps(), 10);
  std::vector<SnapshotFrameInfo> frames;
  ASSERT_TRUE(ListSnapshotFrames(final_path, &frames, nullptr).ok());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].spheres, 2u);
}

}  // namespace
}  // namespace sorter::storage
