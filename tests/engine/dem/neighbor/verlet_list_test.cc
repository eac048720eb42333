#include "engine/dem/neighbor/verlet_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace sorter::engine::dem {
namespace {

struct Spheres {
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  std::vector<uint32_t> owners;
};

// A random dense packing-like cloud: n spheres of radius 1.75..2.8 mm in a box, owners in
// groups of `per_owner` (clumps).
Spheres RandomCloud(int n, double box, int per_owner, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box), r(1.75e-3, 2.8e-3);
  Spheres s;
  for (int k = 0; k < n; ++k) {
    s.centres.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    s.radii.push_back(r(rng));
    s.owners.push_back(static_cast<uint32_t>(k / per_owner));
  }
  return s;
}

std::vector<SpherePair> Sorted(std::vector<SpherePair> p) {
  std::sort(p.begin(), p.end(), [](auto a, auto b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return p;
}

TEST(VerletList, FindsExactlyTheBruteForcePairs) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const Spheres s = RandomCloud(3000, 0.08, 3, seed);
    VerletList list({0.5e-3});
    EXPECT_TRUE(list.Update(s.centres, s.radii, s.owners));
    const auto expected = BruteForcePairs(s.centres, s.radii, s.owners, 0.5e-3);
    EXPECT_GT(expected.size(), 1000u);
    EXPECT_EQ(Sorted(list.pairs()), Sorted(expected));
  }
}

TEST(VerletList, SpheresOfOneClumpNeverPair) {
  Spheres s;
  s.centres = {{0, 0, 0}, {1e-3, 0, 0}, {2e-3, 0, 0}};
  s.radii = {2e-3, 2e-3, 2e-3};
  s.owners = {7, 7, 8};
  VerletList list;
  list.Update(s.centres, s.radii, s.owners);
  ASSERT_EQ(list.pairs().size(), 2u);
  for (const auto& p : list.pairs()) EXPECT_EQ(p.j, 2u);
}

TEST(VerletList, SpheresExactlyOnCellBoundariesAreFound) {
  // Cell edge = 2 r + skin = 5 mm; put spheres on multiples of it along each axis.
  const double r = 2e-3, skin = 1e-3, cell = 2 * r + skin;
  Spheres s;
  for (int k = 0; k < 5; ++k) {
    s.centres.emplace_back(k * cell - 0.1 * skin, 0, 0);
    s.centres.emplace_back(0, k * cell - 0.1 * skin, cell);
  }
  s.radii.assign(s.centres.size(), r);
  for (uint32_t k = 0; k < s.centres.size(); ++k) s.owners.push_back(k);
  VerletList list({skin});
  list.Update(s.centres, s.radii, s.owners);
  EXPECT_EQ(Sorted(list.pairs()), Sorted(BruteForcePairs(s.centres, s.radii, s.owners, skin)));
  EXPECT_FALSE(list.pairs().empty());
}

TEST(VerletList, RebuildsOnlyAfterHalfASkinOfMotion) {
  Spheres s = RandomCloud(500, 0.05, 1, 9);
  const double skin = 1e-3;
  VerletList list({skin});
  list.Update(s.centres, s.radii, s.owners);
  // Every sphere moves 0.45 skin in a random direction: still valid, and the list still
  // holds every pair that is now in contact.
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  Spheres moved = s;
  for (auto& c : moved.centres) c += 0.45 * skin * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  EXPECT_FALSE(list.Update(moved.centres, moved.radii, moved.owners));
  auto in_list = Sorted(list.pairs());
  for (const auto& p : BruteForcePairs(moved.centres, moved.radii, moved.owners, 0.0)) {
    EXPECT_TRUE(std::binary_search(in_list.begin(), in_list.end(), p, [](auto a, auto b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    })) << p.i << "-" << p.j;
  }
  // One sphere past half a skin forces a rebuild.
  moved.centres[17] += Eigen::Vector3d(0.6 * skin, 0, 0);
  EXPECT_TRUE(list.Update(moved.centres, moved.radii, moved.owners));
  EXPECT_EQ(list.rebuilds(), 2);
  // A changed sphere count rebuilds too.
  moved.centres.pop_back();
  moved.radii.pop_back();
  moved.owners.pop_back();
  EXPECT_TRUE(list.Update(moved.centres, moved.radii, moved.owners));
}

TEST(VerletList, SparseWideSceneStaysCorrectWithACoarsenedGrid) {
  Spheres s;
  for (int k = 0; k < 50; ++k) {
    s.centres.emplace_back(k * 10.0, 0, 0);  // 10 m apart: a fine grid would be huge
    s.centres.emplace_back(k * 10.0 + 4e-3, 0, 0);
  }
  s.radii.assign(s.centres.size(), 2.5e-3);
  for (uint32_t k = 0; k < s.centres.size(); ++k) s.owners.push_back(k);
  VerletList list;
  list.Update(s.centres, s.radii, s.owners);
  EXPECT_EQ(list.pairs().size(), 50u);
}

TEST(VerletList, SameInputSameOrder) {
  const Spheres s = RandomCloud(800, 0.04, 2, 5);
  VerletList a, b;
  a.Update(s.centres, s.radii, s.owners);
  b.Update(s.centres, s.radii, s.owners);
  EXPECT_EQ(a.pairs(), b.pairs());
}

}  // namespace
}  // namespace sorter::engine::dem
