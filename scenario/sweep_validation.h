// Validation of the sweep run kind (scenario.run.sweep), in two steps:
//
//  1. CheckSweep, called from the scenario dispatch like every kind's check: the sweep's
//     own fields (axis lengths and values, mixture labels and feed sizes). It does not
//     expand the grid, so it is cheap whatever the request holds.
//  2. ExpandSweepJob, called by CreateJob after step 1 passed: the grid's size against the
//     server's limit (--max-sweep-points), then every point expanded (sweep_expansion.h)
//     and validated as the sorting job it will run as. Only a sweep whose every child is
//     valid queues anything.
//
// A sweep whose every axis is empty is refused: its grid would be the base alone, which is
// a sorting_run job, not a sweep (this is what "an empty product" means here: no axis
// contributes a value).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "scenario/sweep_expansion.h"
#include "scenario/validation_checker.h"
#include "sorter/v1/job.pb.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"

namespace sorter::scenario {

inline constexpr int kMaxSweepAxisValues = 1000;   // per axis
inline constexpr int kDefaultMaxSweepPoints = 500;  // sorterd --max-sweep-points
inline constexpr int kMaxSweepMixtureFeeds = 16;    // components of one mixture (as TransportRun.feed)

// `path` is the path of the SweepRun, "<scenario path>.sweep".
void CheckSweep(Checker& c, const std::string& path, const v1::SweepRun& sweep, const v1::Scenario& scenario);

struct SweepChild {
  SweepPoint point;
  v1::JobSpec spec;  // a sorting_run job: the parent's priority, the point's description as label
};

// `spec` holds a sweep that passed ValidateJobSpec. INVALID_ARGUMENT naming
// "spec.scenario.sweep" when the grid has more than `max_points` points (the message gives
// the limit and the grid's size, axis by axis) or when a point is not a valid sorting job
// (the message names the first such point, its values and the child's own error, and how
// many points fail).
Status ExpandSweepJob(const v1::JobSpec& spec, int max_points, std::vector<SweepChild>* children);

// The same checks, handing each valid point's job spec to `each` in grid order instead of
// keeping them all (the spec lives only during the call). When a point fails, `each` is
// not called for the points after the first failing one, and the result is the error.
Status ForEachSweepChild(const v1::JobSpec& spec, int max_points,
                         const std::function<void(const SweepPoint&, const v1::JobSpec&)>& each);

// The job spec of one point of the (validated) sweep `spec`: the point's sorting run, the
// sweep's priority, the point's description as label. What ExpandSweepJob makes, for one
// point, so that the server can rebuild a point's spec from its sweep (stored once).
v1::JobSpec SweepChildJobSpec(const v1::JobSpec& spec, const SweepPoint& point);

}  // namespace sorter::scenario
