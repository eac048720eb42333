#include "engine/dem/transport/occupancy_raster.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace sorter::engine::dem {

OccupancyRaster::OccupancyRaster(const OccupancyWindow& window, int materials)
    : w_(window),
      nx_(std::max(1, static_cast<int>(std::lround((window.x_max - window.x_min) / window.cell)))),
      ny_(std::max(1, static_cast<int>(std::lround((window.y_max - window.y_min) / window.cell)))),
      materials_(std::min(materials, 32)),
      mask_(static_cast<size_t>(nx_) * ny_, 0) {}

void OccupancyRaster::Clear() { std::fill(mask_.begin(), mask_.end(), 0u); }

void OccupancyRaster::AddSphere(const Eigen::Vector3d& c, double r, int material) {
  if (c.z() > w_.z_max) return;
  const double hx = (w_.x_max - w_.x_min) / nx_, hy = (w_.y_max - w_.y_min) / ny_;
  // Cells whose centres can lie in the disc: centre of cell i at x_min + (i + 0.5) hx.
  const int i0 = std::max(0, static_cast<int>(std::ceil((c.x() - r - w_.x_min) / hx - 0.5)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((c.x() + r - w_.x_min) / hx - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((c.y() - r - w_.y_min) / hy - 0.5)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((c.y() + r - w_.y_min) / hy - 0.5)));
  const uint32_t bit = material >= 0 && material < 32 ? (1u << material) : 0u;
  const uint32_t any = 0x80000000u;  // "covered" even for materials past the 31st
  for (int i = i0; i <= i1; ++i) {
    const double dx = w_.x_min + (i + 0.5) * hx - c.x();
    for (int j = j0; j <= j1; ++j) {
      const double dy = w_.y_min + (j + 0.5) * hy - c.y();
      if (dx * dx + dy * dy <= r * r) mask_[static_cast<size_t>(i) * ny_ + j] |= bit | any;
    }
  }
}

double OccupancyRaster::Fraction(int material) const {
  const uint32_t want = material < 0 ? 0x80000000u : (material < 31 ? (1u << material) : 0u);
  long long covered = 0;
  for (uint32_t m : mask_) covered += (m & want) != 0;
  return static_cast<double>(covered) / static_cast<double>(mask_.size());
}

}  // namespace sorter::engine::dem
