// A single-nozzle field sampled on a rectilinear grid (PHYSICS.md §4, source 2): what a
// CFD export becomes after import (csv_field_import.h) and what storage/grid_field_file.h
// keeps in HDF5.
//
// Nodes: x[i], y[j], z[k] along the nozzle frame's a, y and n axes (single_nozzle_field.h),
// each strictly increasing with at least two entries, not necessarily uniform. The velocity
// at node (i, j, k) is u[3 ((i ny + j) nz + k) + c], c = 0, 1, 2 its a, y, n components (C
// order of an (nx, ny, nz, 3) array, the layout of the HDF5 dataset).
//
// Velocity() interpolates trilinearly inside the closed box [x0, x_last] x [y0, y_last] x
// [z0, z_last], which is the coupling region; outside it returns false. Trilinear
// interpolation reproduces any field linear in each coordinate exactly, and is continuous
// across cells, so a particle crossing a cell face sees no jump.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/fluid/single_nozzle_field.h"

namespace sorter::engine::fluid {

struct GridFieldData {
  std::vector<double> x, y, z;  // m, node coordinates along a, y, n; strictly increasing, >= 2 each
  std::vector<double> u;        // m/s, 3 nx ny nz values, node velocities in the nozzle frame
};

class GridField final : public SingleNozzleField {
 public:
  // InvalidConfig naming the array and the index ("grid.y: must be strictly increasing
  // (y[3] = 0.01 <= y[2] = 0.01)", "grid.u: has 21 values, needs 3 nx ny nz = 24", "grid.u:
  // value 7 is not finite") when `data` breaks the layout above.
  static EngineError Create(GridFieldData data, std::shared_ptr<const GridField>* out);

  bool Velocity(const Eigen::Vector3d& p_local, Eigen::Vector3d* u_local) const override;
  Aabb LocalBounds() const override { return bounds_; }
  double MaxSpeed() const override { return max_speed_; }  // the fastest node (trilinear: no faster between)

  const GridFieldData& data() const { return data_; }
  int nx() const { return static_cast<int>(data_.x.size()); }
  int ny() const { return static_cast<int>(data_.y.size()); }
  int nz() const { return static_cast<int>(data_.z.size()); }
  Eigen::Vector3d NodeVelocity(int i, int j, int k) const {
    const double* v = &data_.u[3 * ((static_cast<size_t>(i) * ny() + j) * nz() + k)];
    return {v[0], v[1], v[2]};
  }

 private:
  explicit GridField(GridFieldData data);
  GridFieldData data_;
  Aabb bounds_;
  double max_speed_ = 0.0;  // m/s
};

// The checks of GridField::Create alone; `prefix` names the arrays ("<prefix>.x").
EngineError ValidateGridFieldData(const GridFieldData& data, const char* prefix = "grid");

}  // namespace sorter::engine::fluid
