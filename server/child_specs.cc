#include "server/child_specs.h"

#include <algorithm>

#include "scenario/sweep_validation.h"

namespace sorter::server {

Status ChildSpecs::ParentOf(const std::string& id, std::shared_ptr<const Parent>* out) {
  {
    std::lock_guard lock(mu_);
    if (auto it = parents_.find(id); it != parents_.end()) {
      order_.remove(id);
      order_.push_front(id);
      *out = it->second;
      return Status::Ok();
    }
  }
  storage::JobRecord record;
  if (Status s = store_->GetById(id, &record); !s.ok()) return s;
  auto parent = std::make_shared<Parent>();
  if (!parent->spec.ParseFromString(record.spec) || !parent->spec.scenario().has_sweep()) {
    return Status::Corruption("sweep " + id + ": stored spec does not parse as a sweep");
  }
  parent->points = scenario::ExpandSweepPoints(parent->spec.scenario());
  std::lock_guard lock(mu_);
  if (parents_.emplace(id, parent).second) {
    order_.push_front(id);
    while (order_.size() > capacity_) {
      parents_.erase(order_.back());
      order_.pop_back();
    }
  }
  *out = std::move(parent);
  return Status::Ok();
}

Status ChildSpecs::Fill(storage::JobRecord* record) {
  if (record->parent_id.empty()) return Status::Ok();
  v1::JobSpec own;
  if (!own.ParseFromString(record->spec)) {
    return Status::Corruption("job " + record->id + ": stored spec does not parse as sorter.v1.JobSpec");
  }
  if (own.has_scenario()) return Status::Ok();  // stored whole (an older server's point)
  std::shared_ptr<const Parent> parent;
  if (Status s = ParentOf(record->parent_id, &parent); !s.ok()) return s;
  if (record->point_index < 0 || static_cast<size_t>(record->point_index) >= parent->points.size()) {
    return Status::Corruption("job " + record->id + ": point " + std::to_string(record->point_index) +
                              " is not in the grid of sweep " + record->parent_id);
  }
  v1::JobSpec whole = scenario::SweepChildJobSpec(parent->spec, parent->points[static_cast<size_t>(record->point_index)]);
  whole.set_label(own.label());
  whole.set_priority(own.priority());
  whole.set_max_wall_seconds(own.max_wall_seconds());
  if (!whole.SerializeToString(&record->spec)) return Status::Internal("cannot serialize job " + record->id + "'s spec");
  return Status::Ok();
}

}  // namespace sorter::server
