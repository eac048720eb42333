// The sweep table and the sweep's final state from its children (no I/O: the caller reads
// the records and result files, sweep_jobs.h).
//
// One SweepRow per child, in point order, with the point's values (sweep_expansion.h) and
// the headline numbers of the child's SortingResult: TNR from the "reject" rate row, TPR
// from the "accept" row (each with its Wilson interval and lost share), and from the
// summary the activations, the narrowed share, the measured particle velocity and the
// wall time. A number that a child does not have is NaN (activations: -1): every number of
// a child that did not succeed or whose result could not be read, TNR of a run without
// reject particles, TPR of one without accept particles. `state` is the child's final
// state ("SUCCEEDED", "FAILED", "CANCELLED"); "SUCCEEDED" with NaN numbers marks a
// result that could not be read. The grid values (belt velocity, mass flow, mixture,
// model, valve mode) are always the point's, as the child was asked to run, so that rows
// are keyed by the grid whatever a child reports (names: sweep_expansion.h).
//
// Final state: CANCELLED when the sweep was cancelled; otherwise SUCCEEDED when every
// child succeeded with a readable sorting result; otherwise FAILED, with the first failed
// child's error code and a message that counts the points that did not succeed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/sweep_expansion.h"
#include "sorter/v1/results.pb.h"
#include "storage/job_store.h"

namespace sorter::server {

struct SweepChildResult {
  storage::JobRecord record;               // the child, terminal
  std::optional<v1::SortingResult> result;  // its sorting result when SUCCEEDED and readable
  std::string read_error;                  // why a SUCCEEDED child's result is missing
};

struct SweepAggregate {
  v1::SweepResult table;
  storage::JobState state = storage::JobState::kFailed;
  int error_code = 0;                      // Status::Code when FAILED
  std::string message;                     // when FAILED
};

// `points` is the parent's grid (ExpandSweepPoints); each child's record.point_index
// selects its point (a row whose index is outside the grid keeps empty point values).
SweepAggregate AggregateSweep(const std::vector<scenario::SweepPoint>& points, const std::vector<SweepChildResult>& children,
                              bool cancel_requested);

}  // namespace sorter::server
