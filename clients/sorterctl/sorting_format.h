// A sorting job's results and nozzle log as text and CSV (`sorterctl results` and
// `sorterctl activations` of a sorting job).
#pragma once

#include <google/protobuf/repeated_ptr_field.h>

#include <string>

#include "sorter/v1/sorting.pb.h"

namespace sorter::cli {

// "sorting summary": one line per quantity (model, valves, belt velocity, mass flow,
// measured particle velocity, the arrangement used with mm, deg and ms, counts of
// particles, activations, narrowed/blocked/merged windows and tracks, simulated and wall
// time, nozzle log rows); then "sorting rates": class, rate (TNR for reject, TPR for
// accept), n (with a fate), correct, wrong, lost, in flight, rate [%] with its Wilson
// 95 % interval, wrong [%], lost [%], mass recovery [%], purity [%]. Numbers a class does
// not have print as "-". With shadow predictions, "sorting predictions": per model n, with
// truth, |time error| mean, rms, p95 [ms], |y error| mean, rms, p95 [mm], share with
// |y error| > pitch/2 [%] (the firing model marked "*"), and a "tracker:" line of its
// diagnostics.
std::string FormatSortingTables(const v1::SortingResult& result);

// The proto field names of SortingRateRow, then one line per rate row (SI units, shares
// as fractions, NaN as "nan").
std::string FormatSortingRatesCsv(const v1::SortingResult& result);

// The nozzle log as a fixed-width table, so that pages print one after another under one
// header: nozzle, particle, issued [ms], requested window [ms], effective window [ms] ("-"
// when blocked), its duration [ms], flags (N narrowed, B blocked, M merged).
std::string ActivationsTableHeader();
std::string FormatActivationsTableRows(const google::protobuf::RepeatedPtrField<v1::NozzleLogRow>& rows);

// The proto field names of NozzleLogRow, comma-separated, and one CSV line per row
// (seconds, booleans as true/false), so pages can be printed one after another.
std::string ActivationsCsvHeader();
std::string FormatActivationsCsvRows(const google::protobuf::RepeatedPtrField<v1::NozzleLogRow>& rows);

}  // namespace sorter::cli
