// A sweep's table as text and CSV (`sorterctl results` of a sweep job).
#pragma once

#include <string>

#include "sorter/v1/results.pb.h"

namespace sorter::cli {

// "sweep (N points, K succeeded)", then one row per point in grid order:
// #, v_belt [m/s], m_dot [g/s], mixture, model, valves, state, TNR [%] with its 95 %
// interval, TPR [%] likewise, lost reject/accept [%], activations, narrowed [%],
// v_p [m/s] (measured), wall [s], job. Numbers a point does not have print as "-".
std::string FormatSweepTable(const v1::SweepResult& result);

// The proto field names of SweepRow, then one line per row (SI units, shares as
// fractions, NaN as "nan"), numbers in shortest round-trip form.
std::string FormatSweepCsv(const v1::SweepResult& result);

}  // namespace sorter::cli
