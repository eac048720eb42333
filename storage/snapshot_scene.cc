// The scene part of a snapshot file (FORMAT.md, "Particle snapshots"): the sorter's quads,
// the nozzle outlets, the jet grid, and labels added to every frame once the run knows them.
#include <hdf5.h>

#include <unordered_map>

#include "storage/hdf5_handle.h"
#include "storage/hdf5_io.h"
#include "storage/snapshot_file.h"
#include "storage/snapshot_names.h"

namespace sorter::storage {
namespace {

// Quads q as corner rows 4q .. 4q+3: the connectivity is the identity.
Status WriteQuads(hid_t file, const char* group, const std::vector<double>& corners) {
  const size_t quads = corners.size() / 12;
  Hid g(H5Gcreate2(file, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) return H5Error(std::string("create ") + group);
  std::vector<int32_t> connectivity(4 * quads);
  for (size_t k = 0; k < connectivity.size(); ++k) connectivity[k] = static_cast<int32_t>(k);
  if (Status s = WriteDataset(g.get(), "corners", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, corners.data(), 4 * quads, 3); !s.ok())
    return s;
  return WriteDataset(g.get(), "quads", H5T_STD_I32LE, H5T_NATIVE_INT32, connectivity.data(), quads, 4);
}

size_t Points(hid_t group, const char* name) {
  Hid set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!set.ok()) return 0;
  Hid space(H5Dget_space(set.get()), H5Sclose);
  return static_cast<size_t>(H5Sget_simple_extent_npoints(space.get()));
}

}  // namespace

Status SnapshotFileWriter::WriteScene(const SnapshotScene& scene) {
  if (file_ < 0) return Status::FailedPrecondition("snapshot file is not open");
  const size_t quads = scene.quad_part.size();
  if (scene.quad_corners.size() != 12 * quads || scene.nozzle_corners.size() % 12 != 0)
    return Status::InvalidArgument("snapshot scene: 12 corner coordinates per quad");
  for (int32_t p : scene.quad_part) {
    if (p < 0 || static_cast<size_t>(p) >= scene.parts.size())
      return Status::InvalidArgument("snapshot scene: part index out of range");
  }
  const int64_t points = scene.jet_dims[0] * scene.jet_dims[1] * scene.jet_dims[2];
  if (points < 0 || scene.jet_velocity.size() != 3 * static_cast<size_t>(points))
    return Status::InvalidArgument("snapshot scene: jet velocity needs 3 values per grid point");
  Hdf5Lock lock;
  if (Status s = WriteQuads(file_, "/snapshots/scene", scene.quad_corners); !s.ok()) return s;
  {
    Hid g(H5Gopen2(file_, "/snapshots/scene", H5P_DEFAULT), H5Gclose);
    if (Status s = WriteDataset(g.get(), "part", H5T_STD_I32LE, H5T_NATIVE_INT32, scene.quad_part.data(), quads, 0); !s.ok())
      return s;
    if (Status s = WriteStringAttribute(g.get(), "parts", JoinNames(scene.parts)); !s.ok()) return s;
  }
  if (!scene.nozzle_corners.empty()) {
    if (Status s = WriteQuads(file_, "/snapshots/nozzles", scene.nozzle_corners); !s.ok()) return s;
  }
  if (points > 0) {
    Hid g(H5Gcreate2(file_, "/snapshots/jet", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.ok()) return H5Error("create /snapshots/jet");
    if (Status s = WriteDataset(g.get(), "origin", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scene.jet_origin, 3, 0); !s.ok()) return s;
    if (Status s = WriteDataset(g.get(), "spacing", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scene.jet_spacing, 3, 0); !s.ok())
      return s;
    // [z][y][x][3]: the slowest axis first, as XDMF's CoRectMesh reads it.
    const hsize_t dims[4] = {static_cast<hsize_t>(scene.jet_dims[2]), static_cast<hsize_t>(scene.jet_dims[1]),
                             static_cast<hsize_t>(scene.jet_dims[0]), 3};
    Hid space(H5Screate_simple(4, dims, nullptr), H5Sclose);
    Hid set(H5Dcreate2(g.get(), "velocity", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (!set.ok() || H5Dwrite(set.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, scene.jet_velocity.data()) < 0)
      return H5Error("write /snapshots/jet/velocity");
  }
  return Status::Ok();
}

Status SnapshotFileWriter::LabelFrames(const std::string& name, const std::vector<std::string>& value_names,
                                       const std::vector<std::pair<uint32_t, int32_t>>& by_clump) {
  if (file_ < 0) return Status::FailedPrecondition("snapshot file is not open");
  std::unordered_map<uint32_t, int32_t> label(by_clump.begin(), by_clump.end());
  Hdf5Lock lock;
  std::vector<uint32_t> clumps;
  std::vector<int32_t> values;
  for (size_t k = 0; k < times_.size(); ++k) {
    const std::string group = "/snapshots/" + SnapshotFrameName(k);
    Hid g(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) return H5Error("open " + group);
    if (Status s = ReadDataset(g.get(), "clump_id", H5T_NATIVE_UINT32, Points(g.get(), "clump_id"), &clumps); !s.ok()) return s;
    values.resize(clumps.size());
    for (size_t i = 0; i < clumps.size(); ++i) {
      const auto it = label.find(clumps[i]);
      values[i] = it == label.end() ? -1 : it->second;
    }
    if (Status s = WriteDataset(g.get(), name.c_str(), H5T_STD_I32LE, H5T_NATIVE_INT32, values.data(), values.size(), 0);
        !s.ok())
      return s;
  }
  Hid root(H5Gopen2(file_, "/snapshots", H5P_DEFAULT), H5Gclose);
  return WriteStringAttribute(root.get(), (name + "_names").c_str(), JoinNames(value_names));
}

Status ReadSnapshotSceneInfo(const std::string& h5_path, SnapshotSceneInfo* out) {
  Hdf5Lock lock;
  Hid file(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::NotFound("cannot open " + h5_path + " as HDF5");
  SnapshotSceneInfo info;
  if (H5Lexists(file.get(), "/snapshots", H5P_DEFAULT) > 0 && H5Lexists(file.get(), "/snapshots/scene", H5P_DEFAULT) > 0) {
    Hid g(H5Gopen2(file.get(), "/snapshots/scene", H5P_DEFAULT), H5Gclose);
    std::string parts;
    if (Status s = ReadStringAttribute(g.get(), "parts", &parts); !s.ok()) return s;
    info.parts = SplitNames(parts);
    info.quads = Points(g.get(), "part");
    if (H5Lexists(file.get(), "/snapshots/nozzles", H5P_DEFAULT) > 0) {
      Hid n(H5Gopen2(file.get(), "/snapshots/nozzles", H5P_DEFAULT), H5Gclose);
      info.nozzles = Points(n.get(), "quads") / 4;
    }
    if (H5Lexists(file.get(), "/snapshots/jet", H5P_DEFAULT) > 0) {
      Hid j(H5Gopen2(file.get(), "/snapshots/jet", H5P_DEFAULT), H5Gclose);
      std::vector<double> origin, spacing;
      if (Status s = ReadDataset(j.get(), "origin", H5T_NATIVE_DOUBLE, 3, &origin); !s.ok()) return s;
      if (Status s = ReadDataset(j.get(), "spacing", H5T_NATIVE_DOUBLE, 3, &spacing); !s.ok()) return s;
      Hid set(H5Dopen2(j.get(), "velocity", H5P_DEFAULT), H5Dclose);
      Hid space(H5Dget_space(set.get()), H5Sclose);
      hsize_t dims[4] = {0, 0, 0, 0};
      if (H5Sget_simple_extent_ndims(space.get()) != 4) return Status::Corruption(h5_path + ": /snapshots/jet/velocity is not 4-D");
      H5Sget_simple_extent_dims(space.get(), dims, nullptr);
      for (int a = 0; a < 3; ++a) {
        info.jet_origin[a] = origin[a];
        info.jet_spacing[a] = spacing[a];
        info.jet_dims[a] = static_cast<int64_t>(dims[2 - a]);
      }
    }
  }
  *out = std::move(info);
  return Status::Ok();
}

}  // namespace sorter::storage
