// The whole job spec of a sweep's point, rebuilt from its sweep. A sweep's base is stored
// once, in the parent's spec; each point's row holds only what is its own (label,
// priority, wall-time limit: a JobSpec without a scenario), so a 500-point sweep of a
// large base writes the base once instead of 500 times. Whoever hands a point's spec on
// (the lease to a worker, GetJob, ListJobs, WatchJob) fills it in here first; a row that
// holds a whole spec (a job of an older server, any non-point job) is left as it is.
//
// The parents' specs and grids are kept in a small cache (a lease or a list page of a
// sweep's points reads one parent, not one per point).
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "scenario/sweep_expansion.h"
#include "sorter/v1/job.pb.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

class ChildSpecs {
 public:
  explicit ChildSpecs(storage::JobStore* store, size_t cached_parents = 8) : store_(store), capacity_(cached_parents) {}

  // Replaces record->spec of a point stored without its scenario by the point's whole
  // spec. Corruption when the parent or the point cannot be found or parsed.
  Status Fill(storage::JobRecord* record);

 private:
  struct Parent {
    v1::JobSpec spec;
    std::vector<scenario::SweepPoint> points;
  };
  Status ParentOf(const std::string& id, std::shared_ptr<const Parent>* out);

  storage::JobStore* const store_;
  const size_t capacity_;
  std::mutex mu_;
  std::list<std::string> order_;  // most recently used first
  std::unordered_map<std::string, std::shared_ptr<const Parent>> parents_;
};

}  // namespace sorter::server
