// A job's HDF5 result file in terms of the API messages (sorter.v1.Results).
//
// Rows of result tables are proto messages (e.g. AdjustmentRow); each becomes a table with
// one column per field, named exactly as the proto field, so the reader maps columns
// back onto fields by name with protobuf reflection and the two sides cannot drift
// apart. Units come from one table in result_tables.cc. Layout: storage/FORMAT.md.
#pragma once

#include <string>

#include "sorter/v1/results.pb.h"
#include "storage/status.h"

namespace sorter::storage {

// Writes `results` (its provenance and run-specific result) with the scenario JSON to
// `final_path` by write-then-rename. A sorting result's nozzle log is not part of the
// message: write the file under a staging name, then append the log with
// storage/nozzle_log_file.h, which publishes it under the final name.
Status WriteResultFile(const std::string& final_path, const std::string& job_id, const std::string& run_kind,
                       const std::string& scenario_json, const v1::Results& results);

// Reads a file written by WriteResultFile. `out->job` and `out->result_file` are set from
// the file's job id and base name. A sorting result comes without its nozzle log
// (nozzle_log_rows says how many rows it has; page them with NozzleLogReader).
Status ReadResultFile(const std::string& path, v1::Results* out, std::string* scenario_json = nullptr);

}  // namespace sorter::storage
