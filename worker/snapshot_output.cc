#include "worker/snapshot_output.h"

#include <filesystem>

namespace sorter::worker {

std::string SnapshotBasePath(const std::string& result_path) {
  const std::string ext = ".h5";
  const bool has_ext = result_path.size() > ext.size() && result_path.ends_with(ext);
  return (has_ext ? result_path.substr(0, result_path.size() - ext.size()) : result_path) + ".particles";
}

SnapshotOutput::SnapshotOutput(std::string result_path)
    : h5_path_(SnapshotBasePath(result_path) + ".h5"), xdmf_path_(SnapshotBasePath(result_path) + ".xdmf") {}

engine::EngineError SnapshotOutput::Begin(const std::vector<std::string>& material_names) {
  writer_ = std::make_unique<storage::SnapshotFileWriter>();
  if (Status s = writer_->Create(h5_path_, material_names); !s.ok()) {
    writer_.reset();
    return engine::EngineError::Numerical("snapshots: " + s.message());
  }
  return engine::EngineError::Ok();
}

engine::EngineError SnapshotOutput::Write(const engine::dem::ParticleSnapshot& f) {
  if (!writer_) return engine::EngineError::Invalid("snapshots: Write before Begin");
  const size_t n = f.centre.size();
  frame_.time = f.time;
  frame_.centre.resize(3 * n);
  frame_.velocity.resize(3 * n);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      frame_.centre[3 * i + k] = f.centre[i][k];
      frame_.velocity[3 * i + k] = i < f.velocity.size() ? f.velocity[i][k] : 0.0;
    }
  }
  frame_.radius = f.radius;
  frame_.clump_id = f.clump_id;
  frame_.material.assign(f.material.begin(), f.material.end());
  // An I/O failure is not the scene's fault, but it must stop the run: report it as
  // numerical trouble (FailedPrecondition) with the file's message.
  if (Status s = writer_->Append(frame_); !s.ok()) return engine::EngineError::Numerical("snapshots: " + s.message());
  return engine::EngineError::Ok();
}

Status SnapshotOutput::Finish() {
  if (!writer_) return Status::Ok();
  if (Status s = writer_->Close(); !s.ok()) return s;
  return storage::WriteXdmfIndex(h5_path_, xdmf_path_, std::filesystem::path(h5_path_).filename().string());
}

}  // namespace sorter::worker
