// Occupancy density (seed §4.1: "the fraction of the total belt area that is
// particle-covered"), measured on a window of the belt before the edge: the window is a
// raster of square cells; a cell is covered when its centre lies inside the vertical
// projection (a disc) of a sphere resting on or near the belt. Overlapping particles
// cover a cell once, so the fraction never exceeds 1. Per material too: a cell covered by
// two materials counts for both.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sorter::engine::dem {

struct OccupancyWindow {
  double x_min = -0.10, x_max = 0.0;  // m
  double y_min = 0.0, y_max = 0.14;   // m
  double z_max = 0.05;                // m: spheres with centres above are in flight, not on the belt
  double cell = 0.5e-3;               // m
};

class OccupancyRaster {
 public:
  OccupancyRaster(const OccupancyWindow& window, int materials);

  void Clear();
  void AddSphere(const Eigen::Vector3d& centre, double radius, int material);
  // Covered fraction of the window: by any material (material < 0) or by one.
  double Fraction(int material = -1) const;

 private:
  OccupancyWindow w_;
  int nx_ = 0, ny_ = 0;
  int materials_ = 0;
  std::vector<uint32_t> mask_;  // per cell: bit m set = covered by material m (m < 32)
};

}  // namespace sorter::engine::dem
