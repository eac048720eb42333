// DemWorld::SortClumpsSpatially (dem_world.h, docs/dem-performance.md "Spatial order"):
// on the uniform point path the clumps are kept in cell order, with the longest extent of
// the clumps the slowest axis and the shortest the fastest.
//
// Why: the contact stage splits the index range between the threads. In the order a bed
// was poured that cut is a horizontal layer, and every pair across it moves centres,
// velocities and forces between the cores each step (5k bed: ~1,500 pairs). In cell order
// the cut is a plane across the longest extent, the smallest section of the bed (~3 times
// fewer pairs there), and a sphere's partners sit near it in memory.
//
// When: at a list build (the list is rebuilt anyway), and only when more than one clump in
// kDisorderShare is out of order along every axis nearly as long as the longest: a settled
// bed is sorted once, a flowing one again once it has mixed. Both the decision and the order depend only on the positions and the
// current order, which a checkpoint holds, so runs stay deterministic and a resumed run
// sorts when the uninterrupted one did. Not with sources or forcings: they see the state
// every step, and their owners find the clumps inserted since the last step at the end of
// the arrays (the sorting run, the transport run).
//
// What changes: the order of the clump arrays; each clump's rank (the contact history's
// key for it) becomes its new index, and the pair and wall histories are re-keyed. A pair
// whose two spheres swap order gets its spring negated, as it is now seen from the other
// sphere. The ids, and so everything a caller knows a clump by, stay.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {
namespace {

// Below this the whole state fits in one core's cache and one thread steps the scene.
constexpr size_t kSortMinClumps = 1024;
constexpr size_t kDisorderShare = 16;
constexpr double kKeptAxisShare = 0.8;
// At most this many cells per axis: a scattered scene gets coarser cells, never an overflow.
constexpr double kMaxCellsPerAxis = 1048575.0;

template <typename T>
void Permute(const std::vector<uint32_t>& old_at, std::vector<T>* values) {
  std::vector<T> out;
  out.reserve(values->size());
  for (uint32_t o : old_at) out.push_back((*values)[o]);
  values->swap(out);
}

}  // namespace

bool DemWorld::SortClumpsSpatially() {
  const size_t n = state_.size();
  if (n < kSortMinClumps || !forcings_.empty() || !sources_.empty()) return false;
  const std::vector<Eigen::Vector3d>& x = state_.position;
  Eigen::Vector3d lo = x[0], hi = x[0];
  for (const Eigen::Vector3d& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!lo.allFinite() || !hi.allFinite()) return false;  // the remove stage reports it
  const Eigen::Vector3d extent = hi - lo;
  const double cell = 2.0 * model_.config().shapes[0].radii[0] + neighbours_.skin();  // the list's cell
  // Cells along an axis, at most kMaxCellsPerAxis (a scattered scene gets coarser ones).
  auto cell_size = [&](int a) { return std::max(cell, extent[a] / kMaxCellsPerAxis); };
  auto cell_count = [&](int a) { return static_cast<uint64_t>(extent[a] / cell_size(a)) + 1; };
  auto cell_of = [&](size_t c, int a) {
    return std::min(static_cast<uint64_t>((x[c][a] - lo[a]) / cell_size(a)), cell_count(a) - 1);
  };
  // How many clumps sit more than one slab (cell along axis a) from the slab their index
  // would have in that order: near zero once sorted along a, whatever settles or jiggles.
  auto disorder_along = [&](int a) {
    std::vector<uint32_t> slab(n), per_slab(cell_count(a), 0);
    for (size_t c = 0; c < n; ++c) slab[c] = static_cast<uint32_t>(cell_of(c, a)), ++per_slab[slab[c]];
    size_t disordered = 0;
    uint32_t at = 0;  // the slab of index c in that order, which ends before index end_of_at
    size_t end_of_at = per_slab[0];
    for (size_t c = 0; c < n; ++c) {
      while (c >= end_of_at) end_of_at += per_slab[++at];
      if (slab[c] + 1 < at || at + 1 < slab[c]) ++disordered;
    }
    return disordered;
  };
  int axis[3] = {0, 1, 2};  // longest extent first
  std::stable_sort(axis, axis + 3, [&](int a, int b) { return extent[a] > extent[b]; });
  // Left as it is while it is in order along an axis nearly as long as the longest: two
  // nearly equal extents (a square bed) cannot then have the clumps reordered back and
  // forth as they swap from one build to the next.
  for (int a : axis) {
    if (extent[a] >= kKeptAxisShare * extent[axis[0]] && disorder_along(a) * kDisorderShare <= n) return false;
  }
  std::vector<uint64_t> key(n);
  for (size_t c = 0; c < n; ++c) {
    uint64_t k = 0;
    for (int a : axis) k = k * cell_count(a) + cell_of(c, a);
    key[c] = k;
  }

  std::vector<uint32_t> old_at(n);  // old index of the clump at each new index
  std::iota(old_at.begin(), old_at.end(), 0u);
  std::stable_sort(old_at.begin(), old_at.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
  std::vector<uint32_t> new_index_of_old(n);
  for (size_t p = 0; p < n; ++p) new_index_of_old[old_at[p]] = static_cast<uint32_t>(p);

  RemapHistoryKeys(new_index_of_old);  // reads the old ranks
  Permute(old_at, &state_.id);
  Permute(old_at, &state_.shape);
  Permute(old_at, &state_.position);
  Permute(old_at, &state_.velocity);
  Permute(old_at, &state_.orientation);
  Permute(old_at, &state_.body_rate);
  Permute(old_at, &state_.force);
  Permute(old_at, &state_.torque);
  std::iota(clump_rank_.begin(), clump_rank_.end(), 0u);
  ahead_valid_ = false;
  // Derived from the order: rebuilt by the neighbour stage that called this.
  layout_valid_ = false;
  centres_valid_ = false;
  partition_valid_ = false;
  neighbours_.Invalidate();
  plate_near_.clear();
  wall_spheres_.clear();
  return true;
}

void DemWorld::RemapHistoryKeys(const std::vector<uint32_t>& new_index_of_old) {
  GatherWallHistory();
  // A sphere key (rank << 5 | local sphere) under the new ranks; false for a clump no
  // longer here (history left from before a removal, which no new pair would match).
  auto remap = [&](uint64_t sphere_key, uint64_t* out) {
    const uint32_t rank = static_cast<uint32_t>(sphere_key >> 5);
    const auto it = std::lower_bound(clump_rank_.begin(), clump_rank_.end(), rank);
    if (it == clump_rank_.end() || *it != rank) return false;
    *out = (static_cast<uint64_t>(new_index_of_old[it - clump_rank_.begin()]) << 5) | (sphere_key & 31u);
    return true;
  };
  // Pair history: only touching slots carry anything (TransferPairHistory); they come out
  // as a list sorted by the new keys, which the rebuild's merge walks.
  struct Carried {
    uint64_t key;
    Eigen::Vector3d xi;
  };
  std::vector<Carried> carried;
  for (size_t k = 0; k < pair_key_.size() && k < pair_touching_.size() && k < pair_xi_.size(); ++k) {
    if (!pair_touching_[k]) continue;
    uint64_t a = 0, b = 0;
    if (!remap(pair_key_[k] >> 32, &a) || !remap(pair_key_[k] & 0xffffffffu, &b)) continue;
    // The spring of pair (i, j) is seen from sphere i (the normal points from j to i).
    carried.push_back(a < b ? Carried{PairKey(a, b), pair_xi_[k]} : Carried{PairKey(b, a), -pair_xi_[k]});
  }
  std::sort(carried.begin(), carried.end(), [](const Carried& p, const Carried& q) { return p.key < q.key; });
  pair_key_.resize(carried.size());
  pair_xi_.resize(carried.size());
  pair_touching_.assign(carried.size(), 1);
  for (size_t k = 0; k < carried.size(); ++k) pair_key_[k] = carried[k].key, pair_xi_[k] = carried[k].xi;
  pair_rolling_.clear();  // the uniform path has no rolling history (fused law, no rolling)
  // Wall history: in sphere-key order, a sphere's walls in their order.
  std::vector<WallHistory> walls;
  walls.reserve(wall_history_.size());
  for (const WallHistory& h : wall_history_) {
    uint64_t key = 0;
    if (remap(h.sphere_key, &key)) walls.push_back({key, h.feature, h.state});
  }
  std::stable_sort(walls.begin(), walls.end(),
                   [](const WallHistory& p, const WallHistory& q) { return p.sphere_key < q.sphere_key; });
  wall_history_.swap(walls);
}

}  // namespace sorter::engine::dem
