// Sorting run results (engine) -> sorter.v1.SortingResult, field for field, rows in the
// engine's order. The nozzle log is not part of the message (it can hold millions of
// rows): NozzleLogBlock converts one block of it at a time for the result file's
// extendible log (storage/nozzle_log_file.h).
#pragma once

#include <google/protobuf/repeated_ptr_field.h>

#include <cstddef>
#include <vector>

#include "engine/sorting/run/sorting_config.h"
#include "sorter/v1/sorting.pb.h"

namespace sorter::worker {

// Everything but the nozzle log; nozzle_log_rows = result.nozzle_log.size().
v1::SortingResult ToSortingResult(const engine::sorting::SortingRunResult& result);

// Rows [first, first + count) of `log` (clamped to its end) into *out, which is cleared.
void NozzleLogBlock(const std::vector<engine::sorting::NozzleLogRow>& log, size_t first, size_t count,
                    google::protobuf::RepeatedPtrField<v1::NozzleLogRow>* out);

}  // namespace sorter::worker
