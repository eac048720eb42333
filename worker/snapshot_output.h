// Particle snapshots of a run, written while it runs to a sidecar HDF5 file next to the
// result file, with its XDMF index for ParaView (storage/snapshot_file.h, FORMAT.md
// "Particle snapshots"). For a result "<dir>/<name>.h5" the files are
// "<dir>/<name>.particles.h5" and "<dir>/<name>.particles.xdmf".
//
//   SnapshotOutput snapshots(request.output_path);
//   config.snapshots = &snapshots;          // an engine::dem::SnapshotSink
//   ... run ...
//   if (Status s = snapshots.Finish(); !s.ok()) return s;
//
// Nothing is written when the run emits no frame. Destroyed without Finish() (a failed
// run), it leaves no file behind.
#pragma once

#include <memory>
#include <string>

#include "engine/dem/transport/particle_snapshot.h"
#include "storage/snapshot_file.h"
#include "storage/status.h"

namespace sorter::worker {

class SnapshotOutput : public engine::dem::SnapshotSink {
 public:
  explicit SnapshotOutput(std::string result_path);

  engine::EngineError Begin(const std::vector<std::string>& material_names) override;
  engine::EngineError Write(const engine::dem::ParticleSnapshot& frame) override;
  engine::EngineError WriteScene(const engine::dem::SnapshotScene& scene) override;
  engine::EngineError LabelParticles(const std::string& name, const std::vector<std::string>& names,
                                     const std::vector<std::pair<uint32_t, int>>& by_clump) override;

  // Publishes the HDF5 file and writes the XDMF next to it.
  Status Finish();

  const std::string& h5_path() const { return h5_path_; }
  const std::string& xdmf_path() const { return xdmf_path_; }
  long long frames() const { return writer_ ? writer_->frames() : 0; }
  bool started() const { return writer_ != nullptr; }

 private:
  std::string h5_path_, xdmf_path_;
  std::unique_ptr<storage::SnapshotFileWriter> writer_;
  storage::SnapshotFrame frame_;  // reused between frames
};

// "<dir>/<name>.particles" for "<dir>/<name>.h5" (or "<path>.particles" without .h5).
std::string SnapshotBasePath(const std::string& result_path);

}  // namespace sorter::worker
