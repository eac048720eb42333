#include "engine/dem/neighbor/verlet_list.h"

#include <omp.h>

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

bool VerletList::Update(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                        std::span<const uint32_t> owners, bool moved) {
  if (!moved && CanCheck(centres.size())) return false;
  Rebuild(centres, radii, owners);
  return true;
}

bool VerletList::NeedsRebuild(std::span<const Eigen::Vector3d> centres) const {
  const double limit2 = 0.25 * config_.skin * config_.skin;
  const long long n = static_cast<long long>(centres.size());
  bool moved = false;
  // Runs every step over every sphere: worth both cores for big scenes.
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(|| : moved) if (n > 4096)
  for (long long k = 0; k < n; ++k) moved = moved || (centres[k] - reference_[k]).squaredNorm() > limit2;
  return moved;
}

void VerletList::Rebuild(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                         std::span<const uint32_t> owners) {
  ++rebuilds_;
  valid_ = true;
  reference_.assign(centres.begin(), centres.end());
  pairs_.clear();
  const size_t n = centres.size();
  offsets_.assign(n + 1, 0);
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

  // Counting sort of spheres by cell; within a cell in index order.
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (size_t k = 0; k < n; ++k) {
    cell_of_[k] = static_cast<uint32_t>(index(coord(centres[k], 0), coord(centres[k], 1), coord(centres[k], 2)));
    ++cell_start_[cell_of_[k] + 1];
  }
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t k = 0; k < n; ++k) sorted_[fill_[cell_of_[k]]++] = static_cast<uint32_t>(k);

  // Rows: every thread takes a contiguous range of spheres i and finds, in the 27 cells
  // around i, the partners j > i, sorted. Rows are then concatenated in thread order, so
  // the list is the same for any thread count.
  const int threads = static_cast<int>(std::min<size_t>(threads_, 1 + n / 2048));
  thread_pairs_.resize(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int part = t; part < threads; part += nt) {
      std::vector<SpherePair>& out = thread_pairs_[part];
      out.clear();
      const size_t begin = n * part / threads, end = n * (part + 1) / threads;
      for (size_t a = begin; a < end; ++a) {
        const uint32_t c = cell_of_[a];
        const int x = static_cast<int>(c % dims[0]), y = static_cast<int>(c / dims[0] % dims[1]),
                  z = static_cast<int>(c / (static_cast<size_t>(dims[0]) * dims[1]));
        const size_t row = out.size();
        for (int nz = std::max(z - 1, 0); nz <= std::min(z + 1, dims[2] - 1); ++nz) {
          for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, dims[1] - 1); ++ny) {
            for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, dims[0] - 1); ++nx) {
              const size_t d = index(nx, ny, nz);
              for (uint32_t s = cell_start_[d]; s < cell_start_[d + 1]; ++s) {
                const uint32_t b = sorted_[s];
                if (b <= a || owners[a] == owners[b]) continue;
                if (Close(centres[a], centres[b], radii[a] + radii[b] + config_.skin)) {
                  out.push_back({static_cast<uint32_t>(a), b});
                }
              }
            }
          }
        }
        std::sort(out.begin() + row, out.end(), [](const SpherePair& p, const SpherePair& q) { return p.j < q.j; });
        offsets_[a + 1] = static_cast<uint32_t>(out.size() - row);
      }
    }
  }
  for (size_t k = 0; k < n; ++k) offsets_[k + 1] += offsets_[k];
  pairs_.resize(offsets_[n]);
  for (int part = 0; part < threads; ++part) {
    const size_t begin = n * part / threads;
    std::copy(thread_pairs_[part].begin(), thread_pairs_[part].end(), pairs_.begin() + offsets_[begin]);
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
