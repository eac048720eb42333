// Particle snapshots: what a run hands to whoever stores frames for viewing (the worker
// writes them to HDF5 with an XDMF index so that ParaView opens them). Spheres, not
// clumps: a viewer draws each sphere as a glyph.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"

namespace sorter::engine::dem {

struct ParticleSnapshot {
  double time = 0.0;                       // s
  std::vector<Eigen::Vector3d> centre;     // m, sphere centres
  std::vector<double> radius;              // m
  std::vector<Eigen::Vector3d> velocity;   // m/s, of the sphere's centre
  std::vector<uint32_t> clump_id;          // stable id of the owning clump
  std::vector<int> material;               // index into the run's material names
};

class SnapshotSink {
 public:
  virtual ~SnapshotSink() = default;
  // Called once before the first frame with the material names the indices refer to.
  virtual EngineError Begin(const std::vector<std::string>& material_names) = 0;
  virtual EngineError Write(const ParticleSnapshot& frame) = 0;
};

}  // namespace sorter::engine::dem
