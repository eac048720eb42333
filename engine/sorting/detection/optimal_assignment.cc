#include "engine/sorting/detection/optimal_assignment.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sorter::engine::sorting {
namespace {

// Minimum-cost perfect matching of a square matrix (all entries finite). Returns, by row,
// the matched column. Shortest augmenting paths over reduced costs a(i, j) - u(i) - v(j),
// one row added per outer iteration; indices are 1-based inside, 0 is the virtual start.
std::vector<int> SolveSquare(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<int> row_of_col(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int j0 = 0;
    std::vector<double> min_reduced(n + 1, inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_of_col[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double reduced = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_reduced[j]) {
          min_reduced[j] = reduced;
          way[j] = j0;
        }
        if (min_reduced[j] < delta) {
          delta = min_reduced[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {  // flip the augmenting path back to the start
      const int j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= n; ++j) col_of_row[row_of_col[j] - 1] = j - 1;
  return col_of_row;
}

}  // namespace

Assignment SolveAssignment(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  Assignment result;
  result.row_to_col.assign(rows, -1);
  result.col_to_row.assign(cols, -1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double c = cost(i, j);
      assert(!std::isnan(c) && c != -std::numeric_limits<double>::infinity());
      if (c == kForbidden) continue;
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  }
  if (lo > hi) return result;  // empty, or nothing allowed

  // Allowed costs shifted into [0, span]: every perfect matching of the padded matrix pairs
  // exactly min(rows, cols) real rows with real columns, so the shift does not change which
  // matching is optimal, and M > n * span makes each forbidden pair dominate.
  const int n = std::max(rows, cols);
  const double span = hi - lo;
  const double forbidden_cost = (span + 1.0) * static_cast<double>(n + 1);
  Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      padded(i, j) = cost(i, j) == kForbidden ? forbidden_cost : cost(i, j) - lo;
    }
  }
  const std::vector<int> col_of_row = SolveSquare(padded);
  for (int i = 0; i < rows; ++i) {
    const int j = col_of_row[i];
    if (j >= cols || cost(i, j) == kForbidden) continue;
    result.row_to_col[i] = j;
    result.col_to_row[j] = i;
    ++result.pairs;
    result.total_cost += cost(i, j);
  }
  return result;
}

}  // namespace sorter::engine::sorting
