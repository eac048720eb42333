// Observed orders of convergence from a work-precision table: successive (row to row) and
// fitted (least squares over a quantity's ladder).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/runs/convergence/convergence_types.h"

namespace sorter::engine::convergence {

// The step a row's order is measured in: its time step, or for an adaptive row
// (tolerance > 0) the mean step, taken as 1 / steps (only ratios enter).
double RowKnob(const ConvergenceRow& row);

// Fills observed_order of every row: against the previous row of the same subject,
// quantity and integrator, in table order; NaN for the first or when an error is zero.
void FillSuccessiveOrders(std::vector<ConvergenceRow>* rows);

// The least-squares slope of log error against log knob over the rows whose error is
// above `floor`; NaN with fewer than two such rows. *fitted receives how many were used.
double FitOrder(const std::vector<const ConvergenceRow*>& rows, double floor, int* fitted);

// What the caller knows about a (quantity, integrator) of its subject.
struct OrderSpec {
  double formal_order = 0.0;
  bool smooth = true;
  std::string note;
  double floor = 0.0;  // errors at or below it are round-off or reference noise
};

// One summary row per (quantity, integrator), in first-appearance order.
std::vector<ConvergenceOrderRow> SummariseOrders(const std::vector<ConvergenceRow>& rows,
                                                 const std::function<OrderSpec(const ConvergenceRow&)>& spec_of);

}  // namespace sorter::engine::convergence
