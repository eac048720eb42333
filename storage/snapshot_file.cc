#include "storage/snapshot_file.h"

#include "storage/hdf5_handle.h"
#include "storage/hdf5_io.h"
#include "storage/snapshot_names.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <utility>

namespace sorter::storage {
namespace {

constexpr int kSnapshotFormatVersion = 1;


herr_t CollectFrame(hid_t, const char* name, const H5L_info_t*, void* data) {
  if (std::strncmp(name, "frame_", 6) == 0) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

SnapshotFileWriter::~SnapshotFileWriter() {
  if (file_ >= 0) {
    Hdf5Lock lock;
    H5Fclose(file_);
  }
  if (!tmp_path_.empty()) ::unlink(tmp_path_.c_str());
}

Status SnapshotFileWriter::Create(const std::string& path, const std::vector<std::string>& materials) {
  if (file_ >= 0) return Status::FailedPrecondition("snapshot file already created");
  for (const std::string& m : materials) {
    if (m.empty() || m.find_first_of(",\n") != std::string::npos)
      return Status::InvalidArgument("snapshot material name \"" + m + "\": empty or with a comma");
  }
  Hdf5Lock lock;
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0 ||
      H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0)
    return H5Error("file access list");
  path_ = path;
  tmp_path_ = path + ".tmp";
  file_ = H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (file_ < 0) return H5Error("create " + tmp_path_);
  Hid group(H5Gcreate2(file_, "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return H5Error("create /snapshots");
  material_count_ = static_cast<int>(materials.size());
  if (Status s = WriteStringAttribute(group.get(), "format", "sorter-snapshots"); !s.ok()) return s;
  if (Status s = WriteNumberAttribute(group.get(), "format_version", kSnapshotFormatVersion); !s.ok()) return s;
  return WriteStringAttribute(group.get(), "materials", JoinNames(materials));
}

Status SnapshotFileWriter::Append(const SnapshotFrame& f) {
  if (file_ < 0) return Status::FailedPrecondition("snapshot file is not open");
  const size_t n = f.size();
  if (f.centre.size() != 3 * n || f.velocity.size() != 3 * n || f.clump_id.size() != n || f.material.size() != n)
    return Status::InvalidArgument("snapshot frame: arrays of different lengths");
  for (int32_t m : f.material) {
    if (m < 0 || m >= material_count_) return Status::InvalidArgument("snapshot frame: material index out of range");
  }
  if ((!f.particle_class.empty() && f.particle_class.size() != n) || (!f.target_nozzle.empty() && f.target_nozzle.size() != n))
    return Status::InvalidArgument("snapshot frame: particle_class or target_nozzle of another length than the spheres");
  Hdf5Lock lock;
  const std::string name = "/snapshots/" + SnapshotFrameName(times_.size());
  Hid g(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) return H5Error("create " + name);
  if (Status s = WriteNumberAttribute(g.get(), "time", f.time); !s.ok()) return s;
  if (Status s = WriteDataset(g.get(), "centre", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.centre.data(), n, 3); !s.ok()) return s;
  if (Status s = WriteDataset(g.get(), "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.radius.data(), n, 0); !s.ok()) return s;
  if (Status s = WriteDataset(g.get(), "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.velocity.data(), n, 3); !s.ok())
    return s;
  if (Status s = WriteDataset(g.get(), "clump_id", H5T_STD_U32LE, H5T_NATIVE_UINT32, f.clump_id.data(), n, 0); !s.ok())
    return s;
  if (Status s = WriteDataset(g.get(), "material", H5T_STD_I32LE, H5T_NATIVE_INT32, f.material.data(), n, 0); !s.ok())
    return s;
  for (const auto& [label, values] : {std::pair<const char*, const std::vector<int32_t>*>{"particle_class", &f.particle_class},
                                      {"target_nozzle", &f.target_nozzle}}) {
    if (values->empty()) continue;
    if (Status s = WriteDataset(g.get(), label, H5T_STD_I32LE, H5T_NATIVE_INT32, values->data(), n, 0); !s.ok()) return s;
  }
  if (!f.nozzle_open.empty()) {
    if (Status s = WriteDataset(g.get(), "nozzle_open", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.nozzle_open.data(),
                                f.nozzle_open.size(), 0);
        !s.ok())
      return s;
  }
  times_.push_back(f.time);
  return Status::Ok();
}

Status SnapshotFileWriter::Close() {
  if (file_ < 0) return Status::FailedPrecondition("snapshot file is not open");
  {
    Hdf5Lock lock;
    {
      Hid g(H5Gopen2(file_, "/snapshots", H5P_DEFAULT), H5Gclose);
      if (Status s = WriteDataset(g.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, times_.data(), times_.size(), 0);
          !s.ok())
        return s;
      if (Status s = WriteNumberAttribute(g.get(), "frame_count", static_cast<double>(times_.size())); !s.ok()) return s;
    }
    if (H5Fclose(file_) < 0) return H5Error("close " + tmp_path_);
    file_ = -1;
  }
  if (Status s = PublishFile(tmp_path_, path_); !s.ok()) return s;
  tmp_path_.clear();
  return Status::Ok();
}

Status ListSnapshotFrames(const std::string& h5_path, std::vector<SnapshotFrameInfo>* frames,
                          std::vector<std::string>* materials) {
  Hdf5Lock lock;
  Hid file(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::NotFound("cannot open " + h5_path + " as HDF5");
  Hid group(H5Gopen2(file.get(), "/snapshots", H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return Status::NotFound(h5_path + ": no /snapshots group");
  std::string names;
  if (Status s = ReadStringAttribute(group.get(), "materials", &names); !s.ok()) return s;
  if (materials) *materials = SplitNames(names);
  std::vector<std::string> children;
  // Frame names are zero-padded, so name order is frame order.
  if (H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, CollectFrame, &children) < 0)
    return H5Error("list " + h5_path + ":/snapshots");
  frames->clear();
  for (const std::string& name : children) {
    Hid g(H5Gopen2(group.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
    SnapshotFrameInfo info;
    info.group = "/snapshots/" + name;
    if (Status s = ReadNumberAttribute(g.get(), "time", &info.time); !s.ok()) return s;
    Hid set(H5Dopen2(g.get(), "radius", H5P_DEFAULT), H5Dclose);
    if (!set.ok()) return Status::Corruption(info.group + ": no radius dataset");
    Hid space(H5Dget_space(set.get()), H5Sclose);
    info.spheres = static_cast<size_t>(H5Sget_simple_extent_npoints(space.get()));
    for (const char* label : kSnapshotLabels) {
      if (H5Lexists(g.get(), label, H5P_DEFAULT) > 0) info.labels.emplace_back(label);
    }
    if (H5Lexists(g.get(), "nozzle_open", H5P_DEFAULT) > 0) {
      Hid open(H5Dopen2(g.get(), "nozzle_open", H5P_DEFAULT), H5Dclose);
      Hid open_space(H5Dget_space(open.get()), H5Sclose);
      info.nozzles = static_cast<size_t>(H5Sget_simple_extent_npoints(open_space.get()));
    }
    frames->push_back(std::move(info));
  }
  return Status::Ok();
}

Status ReadSnapshotFrame(const std::string& h5_path, const std::string& group, SnapshotFrame* out) {
  Hdf5Lock lock;
  Hid file(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::NotFound("cannot open " + h5_path + " as HDF5");
  Hid g(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) return Status::NotFound(h5_path + ": no group " + group);
  SnapshotFrame f;
  if (Status s = ReadNumberAttribute(g.get(), "time", &f.time); !s.ok()) return s;
  Hid set(H5Dopen2(g.get(), "radius", H5P_DEFAULT), H5Dclose);
  Hid space(H5Dget_space(set.get()), H5Sclose);
  const size_t n = static_cast<size_t>(H5Sget_simple_extent_npoints(space.get()));
  if (Status s = ReadDataset(g.get(), "radius", H5T_NATIVE_DOUBLE, n, &f.radius); !s.ok()) return s;
  if (Status s = ReadDataset(g.get(), "centre", H5T_NATIVE_DOUBLE, 3 * n, &f.centre); !s.ok()) return s;
  if (Status s = ReadDataset(g.get(), "velocity", H5T_NATIVE_DOUBLE, 3 * n, &f.velocity); !s.ok()) return s;
  if (Status s = ReadDataset(g.get(), "clump_id", H5T_NATIVE_UINT32, n, &f.clump_id); !s.ok()) return s;
  if (Status s = ReadDataset(g.get(), "material", H5T_NATIVE_INT32, n, &f.material); !s.ok()) return s;
  for (const auto& [label, values] : {std::pair<const char*, std::vector<int32_t>*>{"particle_class", &f.particle_class},
                                      {"target_nozzle", &f.target_nozzle}}) {
    if (H5Lexists(g.get(), label, H5P_DEFAULT) <= 0) continue;
    if (Status s = ReadDataset(g.get(), label, H5T_NATIVE_INT32, n, values); !s.ok()) return s;
  }
  if (H5Lexists(g.get(), "nozzle_open", H5P_DEFAULT) > 0) {
    Hid open(H5Dopen2(g.get(), "nozzle_open", H5P_DEFAULT), H5Dclose);
    Hid open_space(H5Dget_space(open.get()), H5Sclose);
    const size_t nozzles = static_cast<size_t>(H5Sget_simple_extent_npoints(open_space.get()));
    if (Status s = ReadDataset(g.get(), "nozzle_open", H5T_NATIVE_DOUBLE, nozzles, &f.nozzle_open); !s.ok()) return s;
  }
  *out = std::move(f);
  return Status::Ok();
}

Status CopySnapshotsInto(const std::string& staged_result, const std::string& snapshot_h5) {
  Hdf5Lock lock;
  Hid src(H5Fopen(snapshot_h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!src.ok()) return Status::NotFound("cannot open " + snapshot_h5 + " as HDF5");
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI);
  const hid_t dst = H5Fopen(staged_result.c_str(), H5F_ACC_RDWR, fapl.get());
  if (dst < 0) return H5Error("open " + staged_result + " for writing");
  const herr_t copied = H5Ocopy(src.get(), "/snapshots", dst, "/snapshots", H5P_DEFAULT, H5P_DEFAULT);
  const herr_t flushed = copied < 0 ? -1 : H5Fflush(dst, H5F_SCOPE_GLOBAL);
  if (H5Fclose(dst) < 0 || copied < 0 || flushed < 0) return H5Error("copy /snapshots into " + staged_result);
  return Status::Ok();
}

Status PublishWithSnapshots(const std::string& staged_result, const std::string& snapshot_h5,
                            const std::string& final_path) {
  if (Status s = CopySnapshotsInto(staged_result, snapshot_h5); !s.ok()) return s;
  return PublishFile(staged_result, final_path);
}

}  // namespace sorter::storage
