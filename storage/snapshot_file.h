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
#include <utility>
#include <string>
#include <vector>

#include "storage/status.h"

namespace sorter::storage {

// The optional int32 per-sphere datasets of a frame, in the order an index lists them:
// the particle's class, the nozzle of its latest command (both written with the frame) and
// its fate at the end of the run (added by LabelFrames).
inline constexpr const char* kSnapshotLabels[] = {"particle_class", "target_nozzle", "fate"};

struct SnapshotFrame {
  double time = 0.0;              // s
  std::vector<double> centre;     // m, 3 per sphere (x, y, z)
  std::vector<double> radius;     // m
  std::vector<double> velocity;   // m/s, 3 per sphere
  std::vector<uint32_t> clump_id;
  std::vector<int32_t> material;  // index into the file's material names
  // Optional (empty: not written). Per sphere: its particle's class (0 accept, 1 reject)
  // and the nozzle its latest valve command went to (-1 none); per nozzle: the valve's
  // opening fraction.
  std::vector<int32_t> particle_class;
  std::vector<int32_t> target_nozzle;
  std::vector<double> nozzle_open;
  size_t size() const { return radius.size(); }
};

// The scene a sorting run's frames move through (FORMAT.md, "Particle snapshots"): quads
// with a part each, the nozzle outlets as quads, and the jet field on a regular grid.
struct SnapshotScene {
  std::vector<std::string> parts;    // [A-Za-z0-9_-] names
  std::vector<double> quad_corners;  // m, 12 per quad (4 corners x, y, z)
  std::vector<int32_t> quad_part;    // index into parts
  std::vector<double> nozzle_corners;  // m, 12 per nozzle
  double jet_origin[3] = {0, 0, 0};    // m
  double jet_spacing[3] = {0, 0, 0};   // m
  int64_t jet_dims[3] = {0, 0, 0};     // points along x, y, z; a zero = no jet grid
  std::vector<float> jet_velocity;     // m/s, 3 per point, x fastest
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
  // Once, after the last frame (snapshot_scene.cc): /snapshots/scene, /snapshots/nozzles and
  // /snapshots/jet. InvalidArgument when the arrays disagree.
  Status WriteScene(const SnapshotScene& scene);
  // Adds the int32 per-sphere dataset `name` to every frame written, from each sphere's
  // clump id (clumps not in the map get -1), and the value names as the attribute
  // "<name>_names" of /snapshots (snapshot_scene.cc).
  Status LabelFrames(const std::string& name, const std::vector<std::string>& value_names,
                     const std::vector<std::pair<uint32_t, int32_t>>& by_clump);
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
  std::vector<std::string> labels;  // optional int32 per-sphere datasets present, in FORMAT.md order
  size_t nozzles = 0;               // length of nozzle_open, 0 when absent
};

// What a reader or an index needs of /snapshots/scene, /nozzles and /jet (all zero when the
// file has none).
struct SnapshotSceneInfo {
  std::vector<std::string> parts;
  size_t quads = 0, nozzles = 0;
  double jet_origin[3] = {0, 0, 0}, jet_spacing[3] = {0, 0, 0};
  int64_t jet_dims[3] = {0, 0, 0};
};
Status ReadSnapshotSceneInfo(const std::string& h5_path, SnapshotSceneInfo* out);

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

// Copies the /snapshots group of `snapshot_h5` into the file `staged_result` (flushed, not
// published), for a result that is published by another writer (the nozzle log's).
Status CopySnapshotsInto(const std::string& staged_result, const std::string& snapshot_h5);

// Copies the /snapshots group of `snapshot_h5` into the finished file `staged_result`,
// then fsyncs it and renames it to `final_path`: one file carries results and frames, and
// the final name appears only complete (write-then-rename, FORMAT.md).
Status PublishWithSnapshots(const std::string& staged_result, const std::string& snapshot_h5,
                            const std::string& final_path);

}  // namespace sorter::storage
