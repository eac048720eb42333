// Clumps crossing the belt's discharge edge: the velocity "when entering the free flight"
// of seed Fig. 8 (a). A crossing is a clump's centre of mass passing x = edge_x downstream
// between two steps; each clump is counted once, at its first crossing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {

struct EdgeCrossing {
  double time = 0.0;  // s
  uint32_t clump = 0;
  int material = 0;   // transport material index
  double mass = 0.0;  // kg
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
};

class EdgeCounter {
 public:
  // material_of_shape maps model shapes to transport materials; mass_of_shape in kg.
  EdgeCounter(double edge_x, std::vector<int> material_of_shape, std::vector<double> mass_of_shape);

  // Call after every step; appends this step's crossings to *out.
  void Observe(const DemWorld& world, std::vector<EdgeCrossing>* out);
  bool Crossed(uint32_t clump) const { return clump < crossed_.size() && crossed_[clump]; }
  // Checkpoints (docs/checkpoints.md): which clumps were seen upstream and which crossed.
  void SaveState(StateWriter* out) const;
  bool LoadState(StateReader* in);

 private:
  double edge_x_;
  std::vector<int> material_of_shape_;
  std::vector<double> mass_of_shape_;
  std::vector<char> crossed_;      // by clump id
  std::vector<char> upstream_;     // by clump id: seen with x < edge_x
};

// Mean, sample standard deviation and percentiles of a sample (NaN when empty).
struct SampleSummary {
  long long count = 0;
  double mean = 0.0, std = 0.0, p05 = 0.0, p95 = 0.0;
};
SampleSummary Summarise(std::vector<double> values);

}  // namespace sorter::engine::dem
