#include "engine/dem/neighbor/verlet_list.h"

#include <algorithm>
#include <cmath>

namespace sorter::engine::dem {
namespace {

bool Close(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double reach) {
  return (a - b).squaredNorm() < reach * reach;
}

}  // namespace

bool VerletList::Update(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                        std::span<const uint32_t> owners) {
  if (valid_ && centres.size() == reference_.size() && !NeedsRebuild(centres)) return false;
  Rebuild(centres, radii, owners);
  return true;
}

bool VerletList::NeedsRebuild(std::span<const Eigen::Vector3d> centres) const {
  const double limit2 = 0.25 * config_.skin * config_.skin;
  for (size_t k = 0; k < centres.size(); ++k) {
    if ((centres[k] - reference_[k]).squaredNorm() > limit2) return true;
  }
  return false;
}

void VerletList::Rebuild(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                         std::span<const uint32_t> owners) {
  ++rebuilds_;
  valid_ = true;
  reference_.assign(centres.begin(), centres.end());
  pairs_.clear();
  const size_t n = centres.size();
  if (n < 2) return;

  double r_max = 0.0;
  Eigen::Vector3d lo = centres[0], hi = centres[0];
  for (size_t k = 0; k < n; ++k) {
    r_max = std::max(r_max, radii[k]);
    lo = lo.cwiseMin(centres[k]);
    hi = hi.cwiseMax(centres[k]);
  }
  // Cells at least one contact reach wide; coarser when the scene is sparse and wide, so
  // that the grid never needs more than a few cells per sphere.
  double cell = 2.0 * r_max + config_.skin;
  const double max_cells = 8.0 * static_cast<double>(n) + 4096.0;
  Eigen::Array3i dims;
  for (;;) {
    double product = 1.0;
    for (int d = 0; d < 3; ++d) {
      dims[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell)) + 1;
      product *= dims[d];
    }
    if (product <= max_cells) break;
    cell *= std::cbrt(product / max_cells) * 1.01;
  }
  const size_t cells = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  auto coord = [&](const Eigen::Vector3d& p, int d) {
    return std::clamp(static_cast<int>(std::floor((p[d] - lo[d]) / cell)), 0, dims[d] - 1);
  };
  auto index = [&](int x, int y, int z) { return (static_cast<size_t>(z) * dims[1] + y) * dims[0] + x; };

  // Counting sort of spheres by cell.
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (size_t k = 0; k < n; ++k) {
    cell_of_[k] = static_cast<uint32_t>(index(coord(centres[k], 0), coord(centres[k], 1), coord(centres[k], 2)));
    ++cell_start_[cell_of_[k] + 1];
  }
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t k = 0; k < n; ++k) sorted_[fill[cell_of_[k]]++] = static_cast<uint32_t>(k);
  }

  // Half shell: the cell itself and 13 neighbours "after" it.
  static constexpr int kShell[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
                                        {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
                                        {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
  auto try_pair = [&](uint32_t a, uint32_t b) {
    if (owners[a] == owners[b]) return;
    if (!Close(centres[a], centres[b], radii[a] + radii[b] + config_.skin)) return;
    pairs_.push_back(a < b ? SpherePair{a, b} : SpherePair{b, a});
  };
  for (int z = 0; z < dims[2]; ++z) {
    for (int y = 0; y < dims[1]; ++y) {
      for (int x = 0; x < dims[0]; ++x) {
        const size_t c = index(x, y, z);
        for (uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
          for (uint32_t t = s + 1; t < cell_start_[c + 1]; ++t) try_pair(sorted_[s], sorted_[t]);
        }
        for (const auto& o : kShell) {
          const int nx = x + o[0], ny = y + o[1], nz = z + o[2];
          if (nx < 0 || ny < 0 || nz < 0 || nx >= dims[0] || ny >= dims[1] || nz >= dims[2]) continue;
          const size_t d = index(nx, ny, nz);
          for (uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            for (uint32_t t = cell_start_[d]; t < cell_start_[d + 1]; ++t) try_pair(sorted_[s], sorted_[t]);
          }
        }
      }
    }
  }
}

std::vector<SpherePair> BruteForcePairs(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                                        std::span<const uint32_t> owners, double skin) {
  std::vector<SpherePair> out;
  for (uint32_t a = 0; a < centres.size(); ++a) {
    for (uint32_t b = a + 1; b < centres.size(); ++b) {
      if (owners[a] != owners[b] && Close(centres[a], centres[b], radii[a] + radii[b] + skin)) out.push_back({a, b});
    }
  }
  return out;
}

}  // namespace sorter::engine::dem
