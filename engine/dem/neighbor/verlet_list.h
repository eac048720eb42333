// Verlet neighbour list over a uniform cell grid (PHYSICS.md §3, "Neighbour search").
//
// Candidate pairs are all spheres closer than r_i + r_j + skin. The list stays valid
// while no sphere has moved more than skin/2 since it was built (two spheres closing in
// on each other by skin/2 each is the worst case), so it is rebuilt only then, or when
// the set of spheres changed. Building bins the spheres into cubic cells of edge
// 2 r_max + skin over the bounding box of the spheres, sorted by cell (counting sort),
// and pairs each cell with itself and its 13 forward neighbours (half shell), so every
// pair is visited once. Cost is linear in the number of spheres and independent of the
// domain's size, and the order of the pairs depends only on the positions (no hashing,
// no threads), which keeps runs bit-reproducible.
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
  // The next Update rebuilds (e.g. after spheres were inserted or removed).
  void Invalidate() { valid_ = false; }

  const std::vector<SpherePair>& pairs() const { return pairs_; }
  long long rebuilds() const { return rebuilds_; }
  double skin() const { return config_.skin; }

 private:
  bool NeedsRebuild(std::span<const Eigen::Vector3d> centres) const;
  void Rebuild(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
               std::span<const uint32_t> owners);

  NeighborConfig config_;
  bool valid_ = false;
  long long rebuilds_ = 0;
  std::vector<Eigen::Vector3d> reference_;  // centres at the last build
  std::vector<SpherePair> pairs_;
  // Scratch kept between builds to avoid reallocation.
  std::vector<uint32_t> cell_of_, cell_start_, sorted_;
};

// All pairs by brute force, for tests and for tiny scenes.
std::vector<SpherePair> BruteForcePairs(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
                                        std::span<const uint32_t> owners, double skin);

}  // namespace sorter::engine::dem
