// Particle snapshot files: frames of spheres (centres, radii, velocities, clump ids,
// material indices, time) in HDF5 under /snapshots, and an XDMF 3 index so that ParaView
// opens them as a time series of point clouds (layout: storage/FORMAT.md, "Particle
// snapshots"). Plain structs: storage knows nothing of the engine.
//
// HDF5 calls here take this file's own process-wide mutex, not result_file.cc's: a
// process must not write a snapshot file and a result file from two threads at once with
// a serial HDF5 build (the worker writes them one after the other).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "storage/status.h"

namespace sorter::storage {

struct SnapshotFrame {
  double time = 0.0;              // s
  std::vector<double> centre;     // m, 3 per sphere (x, y, z)
  std::vector<double> radius;     // m
  std::vector<double> velocity;   // m/s, 3 per sphere
  std::vector<uint32_t> clump_id;
  std::vector<int32_t> material;  // index into the file's material names
  size_t size() const { return radius.size(); }
};

// Writes <path>.tmp frame by frame; Close() writes the frame times, closes, fsyncs and
// renames it to <path>. Destroyed without Close(), it removes the .tmp.
class SnapshotFileWriter {
 public:
  SnapshotFileWriter() = default;
  ~SnapshotFileWriter();
  SnapshotFileWriter(const SnapshotFileWriter&) = delete;
  SnapshotFileWriter& operator=(const SnapshotFileWriter&) = delete;

  // `materials`: the names material indices refer to, [A-Za-z0-9_-] each.
  Status Create(const std::string& path, const std::vector<std::string>& materials);
  // InvalidArgument when the arrays disagree in length or a material index is out of range.
  Status Append(const SnapshotFrame& frame);
  Status Close();
  long long frames() const { return static_cast<long long>(times_.size()); }

 private:
  int64_t file_ = -1;
  std::string path_, tmp_path_;
  int material_count_ = 0;
  std::vector<double> times_;
};

// What an index or a reader needs of one frame: its group and its size.
struct SnapshotFrameInfo {
  std::string group;  // e.g. "/snapshots/frame_000003"
  double time = 0.0;
  size_t spheres = 0;
};

// The frames of the /snapshots group of any file (a snapshot file or a result file that
// carries one), in time order, and the material names.
Status ListSnapshotFrames(const std::string& h5_path, std::vector<SnapshotFrameInfo>* frames,
                          std::vector<std::string>* materials);

// Reads one frame back (tests, tools).
Status ReadSnapshotFrame(const std::string& h5_path, const std::string& group, SnapshotFrame* out);

// Writes the XDMF 3 index of `h5_path`'s /snapshots to `xdmf_path` (via .tmp and rename);
// datasets are referenced as "<h5_name_in_xdmf>:/snapshots/frame_N/...", so pass the HDF5
// file's name relative to the XDMF file's folder (usually its base name).
Status WriteXdmfIndex(const std::string& h5_path, const std::string& xdmf_path, const std::string& h5_name_in_xdmf);

// Copies the /snapshots group of `snapshot_h5` into the finished file `staged_result`,
// then fsyncs it and renames it to `final_path`: one file carries results and frames, and
// the final name appears only complete (write-then-rename, FORMAT.md).
Status PublishWithSnapshots(const std::string& staged_result, const std::string& snapshot_h5,
                            const std::string& final_path);

}  // namespace sorter::storage
