// The assignment solver: small matrices with known optima (square, rectangular, negative,
// gated-out entries) and random 6 x 6 matrices against a brute-force search over all
// permutations with the same contract (most allowed pairs, then least cost).
#include "engine/sorting/detection/optimal_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace sorter::engine::sorting {
namespace {

constexpr double X = kForbidden;

Eigen::MatrixXd Matrix(int rows, int cols, std::initializer_list<double> values) {
  Eigen::MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  }
  return m;
}

TEST(SolveAssignment, KnownSquareOptimum) {
  const Assignment a = SolveAssignment(Matrix(3, 3, {4, 1, 3, 2, 0, 5, 3, 2, 2}));
  EXPECT_EQ(a.pairs, 3);
  EXPECT_EQ(a.total_cost, 5.0);  // 1 + 2 + 2
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(a.col_to_row, (std::vector<int>{1, 0, 2}));
}

TEST(SolveAssignment, RectangularBothWays) {
  const Eigen::MatrixXd wide = Matrix(2, 3, {1, 2, 3, 2, 4, 6});
  const Assignment a = SolveAssignment(wide);
  EXPECT_EQ(a.pairs, 2);
  EXPECT_EQ(a.total_cost, 4.0);  // (0, 1) + (1, 0), not the greedy (0, 0) + (1, 1) = 5
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0}));
  EXPECT_EQ(a.col_to_row, (std::vector<int>{1, 0, -1}));
  const Assignment b = SolveAssignment(wide.transpose());
  EXPECT_EQ(b.pairs, 2);
  EXPECT_EQ(b.total_cost, 4.0);
  EXPECT_EQ(b.row_to_col, (std::vector<int>{1, 0, -1}));
}

TEST(SolveAssignment, NegativeCosts) {
  const Assignment a = SolveAssignment(Matrix(2, 2, {-5, -1, -2, -3}));
  EXPECT_EQ(a.total_cost, -8.0);
}

TEST(SolveAssignment, GatedEntriesAreNeverUsed) {
  // The most pairs first: both rows assigned (1 + 10), not the cheapest single pair.
  Assignment a = SolveAssignment(Matrix(2, 2, {1, 2, X, 10}));
  EXPECT_EQ(a.pairs, 2);
  EXPECT_EQ(a.total_cost, 11.0);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{0, 1}));
  // Only column 0 is reachable: one pair, the cheaper row.
  a = SolveAssignment(Matrix(2, 2, {3, X, 2, X}));
  EXPECT_EQ(a.pairs, 1);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{-1, 0}));
  EXPECT_EQ(a.total_cost, 2.0);
  // Nothing allowed, and nothing at all.
  a = SolveAssignment(Matrix(2, 2, {X, X, X, X}));
  EXPECT_EQ(a.pairs, 0);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{-1, -1}));
  a = SolveAssignment(Eigen::MatrixXd(0, 3));
  EXPECT_EQ(a.pairs, 0);
  EXPECT_EQ(a.col_to_row, (std::vector<int>{-1, -1, -1}));
}

struct Best {
  int pairs = -1;
  double cost = 0.0;
};

// Every permutation of the padded square matrix; lexicographic (most pairs, least cost).
Best BruteForce(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(std::max(cost.rows(), cost.cols()));
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  Best best;
  do {
    int pairs = 0;
    double total = 0.0;
    for (int i = 0; i < cost.rows(); ++i) {
      if (perm[i] >= cost.cols() || cost(i, perm[i]) == kForbidden) continue;
      ++pairs;
      total += cost(i, perm[i]);
    }
    if (pairs > best.pairs || (pairs == best.pairs && total < best.cost)) best = {pairs, total};
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void ExpectMatchesBruteForce(int rows, int cols, double forbidden_share, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> value(-10.0, 30.0), coin(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) cost(i, j) = coin(rng) < forbidden_share ? kForbidden : value(rng);
    }
    const Assignment a = SolveAssignment(cost);
    const Best b = BruteForce(cost);
    ASSERT_EQ(a.pairs, b.pairs) << "trial " << trial << "\n" << cost;
    // The same sum in a different order: a few ulps of 30 * 6.
    ASSERT_NEAR(a.total_cost, b.cost, 1e-12) << "trial " << trial << "\n" << cost;
    // The reported pairs are consistent and allowed.
    for (int i = 0; i < rows; ++i) {
      if (a.row_to_col[i] < 0) continue;
      ASSERT_EQ(a.col_to_row[a.row_to_col[i]], i);
      ASSERT_NE(cost(i, a.row_to_col[i]), kForbidden);
    }
  }
}

TEST(SolveAssignment, MatchesBruteForceOnRandomSquareMatrices) { ExpectMatchesBruteForce(6, 6, 0.0, 1); }
TEST(SolveAssignment, MatchesBruteForceWithGatedEntries) { ExpectMatchesBruteForce(6, 6, 0.4, 2); }
TEST(SolveAssignment, MatchesBruteForceOnRectangularMatrices) {
  ExpectMatchesBruteForce(4, 6, 0.3, 3);
  ExpectMatchesBruteForce(6, 4, 0.3, 4);
}

}  // namespace
}  // namespace sorter::engine::sorting
