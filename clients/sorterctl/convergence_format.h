// The convergence run's results as text (`sorterctl results`): the work-precision table
// and the per-quantity orders.
#pragma once

#include <string>

#include "sorter/v1/results.pb.h"

namespace sorter::cli {

// "convergence <subject> (reference: ...)": quantity, integrator, step [s], tol, value,
// reference, error, [interval] (sorting rates, in %), wall [ms], steps, order; then
// "observed orders": quantity, integrator, fitted, formal, rows, smooth, note.
std::string FormatConvergenceTables(const v1::ConvergenceResult& result);

}  // namespace sorter::cli
