// Results of a job as text tables and CSV (`sorterctl results`).
#pragma once

#include <string>

#include "sorter/v1/results.pb.h"

namespace sorter::cli {

// One table per material (in the order of first appearance), lengths in mm and times in ms:
// v_belt [m/s], v_p [m/s], dalpha [deg], dbeta [deg], dx_c [mm], dx_n [mm], dt [ms],
// tau [ms], x_A [mm], hits (hits_timing/particle_count).
std::string FormatAdjustmentTables(const v1::AdjustmentResult& result);

// "work-precision (<material> at <v> m/s)": integrator, step [s], tol, end-point error [m],
// wall [us], steps, order; the seed setting's row is marked with '*'. Empty if no rows.
std::string FormatWorkPrecisionTable(const v1::WorkPrecision& work_precision);

// Transport study (edge statistics and point summary), velocities in m/s, mass flows in
// g/s, occupancy and slip in %:
//  "transport edge (<mass flow> g/s)": v_belt, material, n, v_mean, v_std, v_p05, v_p95,
//    |v_y|, occ [%], slip [%]; one table per mass flow, rows by belt velocity then material;
//  "transport points": v_belt, m_dot [g/s], occ [%], occ_std [%], inserted, crossed, lost,
//    deferred, peak, steps, wall [s], Msphere-steps/s.
std::string FormatTransportTables(const v1::TransportResult& result);

// Everything `results --format table` prints: provenance, the tables, "HDF5: <path>".
std::string FormatResultsText(const v1::Results& results);

// The proto field names of AdjustmentRow, comma-separated, in declaration order.
std::string AdjustmentCsvHeader();

// The header, then one line per adjustment row; numbers in shortest round-trip form, SI units.
std::string FormatAdjustmentCsv(const v1::AdjustmentResult& result);

// The proto field names of TransportEdgeRow, then one line per edge row (SI units).
std::string FormatTransportEdgeCsv(const v1::TransportResult& result);

// `results --format csv` for any run kind: the adjustment table, or the transport edge table
// (a sorting job: its rates table, sorting_format.h).
std::string FormatResultsCsv(const v1::Results& results);

}  // namespace sorter::cli
