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
  frame_.particle_class.assign(f.particle_class.begin(), f.particle_class.end());
  frame_.target_nozzle.assign(f.target_nozzle.begin(), f.target_nozzle.end());
  frame_.nozzle_open = f.nozzle_open;
  // An I/O failure is not the scene's fault, but it must stop the run: report it as
  // numerical trouble (FailedPrecondition) with the file's message.
  if (Status s = writer_->Append(frame_); !s.ok()) return engine::EngineError::Numerical("snapshots: " + s.message());
  return engine::EngineError::Ok();
}

namespace {

void Flatten(const std::vector<Eigen::Vector3d>& points, std::vector<double>* out) {
  out->clear();
  out->reserve(3 * points.size());
  for (const Eigen::Vector3d& p : points) out->insert(out->end(), {p.x(), p.y(), p.z()});
}

}  // namespace

engine::EngineError SnapshotOutput::WriteScene(const engine::dem::SnapshotScene& scene) {
  if (!writer_) return engine::EngineError::Invalid("snapshots: WriteScene before Begin");
  storage::SnapshotScene s;
  s.parts = scene.parts;
  Flatten(scene.quad_corners, &s.quad_corners);
  s.quad_part.assign(scene.quad_part.begin(), scene.quad_part.end());
  Flatten(scene.nozzle_corners, &s.nozzle_corners);
  for (int a = 0; a < 3; ++a) {
    s.jet_origin[a] = scene.jet_origin[a];
    s.jet_spacing[a] = scene.jet_spacing[a];
    s.jet_dims[a] = scene.jet_dims[a];
  }
  s.jet_velocity = scene.jet_velocity;
  if (Status st = writer_->WriteScene(s); !st.ok()) return engine::EngineError::Numerical("snapshots: " + st.message());
  return engine::EngineError::Ok();
}

engine::EngineError SnapshotOutput::LabelParticles(const std::string& name, const std::vector<std::string>& names,
                                                   const std::vector<std::pair<uint32_t, int>>& by_clump) {
  if (!writer_) return engine::EngineError::Invalid("snapshots: LabelParticles before Begin");
  std::vector<std::pair<uint32_t, int32_t>> labels(by_clump.begin(), by_clump.end());
  if (Status st = writer_->LabelFrames(name, names, labels); !st.ok())
    return engine::EngineError::Numerical("snapshots: " + st.message());
  return engine::EngineError::Ok();
}

Status SnapshotOutput::Finish() {
  if (!writer_) return Status::Ok();
  if (Status s = writer_->Close(); !s.ok()) return s;
  return storage::WriteXdmfIndex(h5_path_, xdmf_path_, std::filesystem::path(h5_path_).filename().string());
}

}  // namespace sorter::worker
