// Particle snapshots: what a run hands to whoever stores frames for viewing (the worker
// writes them to HDF5 with an XDMF index so that ParaView opens them). Spheres, not
// clumps: a viewer draws each sphere as a glyph.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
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
  // A sorting run's (empty otherwise): per sphere its particle's class (0 accept, 1
  // reject) and the nozzle its latest valve command went to (-1: none); per nozzle of
  // the bar its valve's opening fraction [0, 1] at this time.
  std::vector<int> particle_class;
  std::vector<int> target_nozzle;
  std::vector<double> nozzle_open;
};

// The sorter as a viewer draws it, written once per run: flat quads (belt, chute, side
// walls, containers, any wall), one small quad per nozzle outlet, and the nozzle bar's air
// field with every valve open sampled on a regular grid.
struct SnapshotScene {
  std::vector<std::string> parts;           // part names the quads refer to
  std::vector<Eigen::Vector3d> quad_corners;  // m, 4 per quad, counterclockwise
  std::vector<int> quad_part;               // index into parts, one per quad
  std::vector<Eigen::Vector3d> nozzle_corners;  // m, 4 per nozzle, in nozzle order
  // The jet grid (none when jet_dims has a zero): origin and spacing [m], points per
  // axis, and the air velocity [m/s], 3 per point with x fastest, then y, then z.
  Eigen::Vector3d jet_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d jet_spacing = Eigen::Vector3d::Zero();
  int jet_dims[3] = {0, 0, 0};
  std::vector<float> jet_velocity;
};

class SnapshotSink {
 public:
  virtual ~SnapshotSink() = default;
  // Called once before the first frame with the material names the indices refer to.
  virtual EngineError Begin(const std::vector<std::string>& material_names) = 0;
  virtual EngineError Write(const ParticleSnapshot& frame) = 0;
  // After the last frame (sorting runs): the scene, then each particle's final label
  // (e.g. "fate": index into `names`, by clump id; particles not listed get -1).
  virtual EngineError WriteScene(const SnapshotScene&) { return EngineError::Ok(); }
  virtual EngineError LabelParticles(const std::string& /*name*/, const std::vector<std::string>& /*names*/,
                                     const std::vector<std::pair<uint32_t, int>>& /*by_clump*/) {
    return EngineError::Ok();
  }
};

}  // namespace sorter::engine::dem
