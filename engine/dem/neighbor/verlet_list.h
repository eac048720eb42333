// Verlet neighbour list over a uniform cell grid (PHYSICS.md §3, "Neighbour search").
//
// Candidate pairs are all spheres closer than r_i + r_j + skin. The list stays valid
// while no sphere has moved more than skin/2 since it was built (two spheres closing in
// on each other by skin/2 each is the worst case), so it is rebuilt only then, or when
// the set of spheres changed. Building bins the spheres into cubic cells of edge
// 2 r_max + skin over the bounding box of the spheres, sorted by cell (counting sort),
// and looks for the partners j > i of each sphere i in the 27 cells around it. Cost is
// linear in the number of spheres and independent of the domain's size.
//
// The pairs come sorted by (i, j), as a half list in compressed rows: the partners of i
// are pairs()[offsets()[i] .. offsets()[i + 1]). The order depends only on the positions
// (no hashing, and threads fill disjoint rows), so runs are bit-reproducible for any
// thread count, and a caller that numbers its spheres by a stable key in the same order
// can carry per-pair data across rebuilds by a sorted merge.
//
// Spheres of the same owner (one clump) never pair: a clump's spheres do not interact.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace sorter::engine::dem {

struct SpherePair {
  uint32_t i = 0, j = 0;  // sphere indices, i < j
  bool operator==(const SpherePair&) const = default;
};

struct NeighborConfig {
  double skin = 0.5e-3;  // m, added to the contact distance; default 0.5 mm (~0.1 diameters)
};

class VerletList {
 public:
  explicit VerletList(NeighborConfig config = {}) : config_(config) {}

  // Makes the pair list valid for these spheres; rebuilds only when needed. Returns true
  // when it rebuilt. All spans have one entry per sphere.
  bool Update(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
              std::span<const uint32_t> owners);
  // The same, with the displacement check done by the caller (fused into its own pass
  // over the spheres): `moved` is true when MovedTooFar held for some sphere, or when the
  // caller could not check (CanCheck false).
  bool Update(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
              std::span<const uint32_t> owners, bool moved);
  // Whether a caller's displacement check over n spheres is meaningful.
  bool CanCheck(size_t n) const { return valid_ && reference_.size() == n; }
  // Sphere k at centre c has moved far enough since the build to need a rebuild.
  bool MovedTooFar(size_t k, const Eigen::Vector3d& c) const {
    return (c - reference_[k]).squaredNorm() > 0.25 * config_.skin * config_.skin;
  }
  // The next Update rebuilds (e.g. after spheres were inserted or removed).
  void Invalidate() { valid_ = false; }
  // Workers for the displacement check and the rebuild (OpenMP); the result does not
  // depend on it. Default 1.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }

  const std::vector<SpherePair>& pairs() const { return pairs_; }
  // Row starts, one per sphere plus one: the pairs of sphere i are [offsets[i], offsets[i+1]).
  const std::vector<uint32_t>& offsets() const { return offsets_; }
  long long rebuilds() const { return rebuilds_; }
  // For checkpoints (DemWorld::SaveState): a valid list is rebuilt exactly by Update from
  // the centres it was built from.
  bool valid() const { return valid_; }
  const std::vector<Eigen::Vector3d>& reference() const { return reference_; }
  double skin() const { return config_.skin; }

 private:
  bool NeedsRebuild(std::span<const Eigen::Vector3d> centres) const;
  void Rebuild(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
               std::span<const uint32_t> owners);

  NeighborConfig config_;
  int threads_ = 1;
  bool valid_ = false;
  long long rebuilds_ = 0;
  std::vector<Eigen::Vector3d> reference_;  // centres at the last build
  std::vector<SpherePair> pairs_;
  std::vector<uint32_t> offsets_;
  // Scratch kept between builds to avoid reallocation.
  std::vector<uint32_t> cell_of_, cell_start_, sorted_, fill_;
  std::vector<std::vector<SpherePair>> thread_pairs_;
};

// All pairs by brute force, for tests and for tiny scenes.
std::vector<SpherePair> BruteForcePairs(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                                        std::span<const uint32_t> owners, double skin);

}  // namespace sorter::engine::dem
