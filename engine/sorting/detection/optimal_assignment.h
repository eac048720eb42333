// Optimal assignment of rows (tracks) to columns (measurements) for global-nearest-
// neighbour association: the Hungarian method in its O(n^3) shortest-augmenting-path form
// with row and column potentials (Kuhn-Munkres as refined by Jonker and Volgenant).
// Written here because Debian ships no maintained C++ package for it.
//
// Contract: cost is rows x cols, any shape; an entry of kForbidden (+inf, e.g. outside a
// gate) may not be used. Among all assignments that use only allowed pairs the result has
// the most pairs, and among those the least total cost. Each row gets at most one column
// and each column at most one row.
//
// How: the matrix is padded to n x n = max(rows, cols) with zero-cost dummy entries (a row
// matched to a dummy column is unassigned), and forbidden entries get a cost M larger than
// n times the span of the allowed costs, so one forbidden pair more always costs more than
// any rearrangement of allowed ones; pairs with cost M are dropped afterwards. Costs may be
// negative. Deterministic: the same matrix gives the same assignment.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace sorter::engine::sorting {

inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

struct Assignment {
  std::vector<int> row_to_col;   // by row: the assigned column, or -1
  std::vector<int> col_to_row;   // by column: the assigned row, or -1
  int pairs = 0;                 // assigned pairs
  double total_cost = 0.0;       // sum of the assigned pairs' costs
};

// REQUIRES: no entry is NaN or -inf.
Assignment SolveAssignment(const Eigen::MatrixXd& cost);

}  // namespace sorter::engine::sorting
