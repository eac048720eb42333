#include "server/sweep_aggregation.h"

#include <limits>

#include "storage/status.h"

namespace sorter::server {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void FillUnknownNumbers(v1::SweepRow* row) {
  row->set_tnr(kNaN);
  row->set_tnr_lo(kNaN);
  row->set_tnr_hi(kNaN);
  row->set_tpr(kNaN);
  row->set_tpr_lo(kNaN);
  row->set_tpr_hi(kNaN);
  row->set_reject_lost_share(kNaN);
  row->set_accept_lost_share(kNaN);
  row->set_activations(-1);
  row->set_narrowed_share(kNaN);
  row->set_measured_particle_velocity(kNaN);
  row->set_wall_time_seconds(kNaN);
}

void FillFromResult(const v1::SortingResult& result, v1::SweepRow* row) {
  for (const v1::SortingRateRow& rate : result.rates()) {
    if (rate.particle_class() == "reject") {
      row->set_tnr(rate.rate());
      row->set_tnr_lo(rate.rate_lo());
      row->set_tnr_hi(rate.rate_hi());
      row->set_reject_lost_share(rate.lost_share());
    } else if (rate.particle_class() == "accept") {
      row->set_tpr(rate.rate());
      row->set_tpr_lo(rate.rate_lo());
      row->set_tpr_hi(rate.rate_hi());
      row->set_accept_lost_share(rate.lost_share());
    }
  }
  if (result.summary_size() > 0) {
    const v1::SortingSummaryRow& s = result.summary(0);
    row->set_activations(s.activations());
    row->set_narrowed_share(s.narrowed_share());
    row->set_measured_particle_velocity(s.measured_particle_velocity());
    row->set_wall_time_seconds(s.wall_time_seconds());
  }
}

}  // namespace

SweepAggregate AggregateSweep(const std::vector<SweepPoint>& points, const std::vector<SweepChildResult>& children,
                              bool cancel_requested) {
  SweepAggregate out;
  int not_ok = 0, failed = 0, cancelled = 0, unreadable = 0;
  const SweepChildResult* first_bad = nullptr;
  for (const SweepChildResult& child : children) {
    const storage::JobRecord& r = child.record;
    v1::SweepRow* row = out.table.add_rows();
    row->set_child_job("jobs/" + r.id);
    if (r.point_index >= 0 && static_cast<size_t>(r.point_index) < points.size()) {
      const SweepPoint& p = points[static_cast<size_t>(r.point_index)];
      row->set_belt_velocity(p.belt_velocity);
      row->set_mass_flow(p.mass_flow);
      row->set_mixture(p.mixture);
      row->set_model(SortingModelRowName(p.model));
      row->set_valve_mode(ValveModeRowName(p.valve_mode));
    } else {
      row->set_belt_velocity(kNaN);
      row->set_mass_flow(kNaN);
    }
    row->set_state(storage::JobStateName(r.state));
    FillUnknownNumbers(row);

    const bool ok = r.state == storage::JobState::kSucceeded && child.result.has_value();
    if (ok) {
      FillFromResult(*child.result, row);
      continue;
    }
    ++not_ok;
    if (r.state == storage::JobState::kCancelled) {
      ++cancelled;
    } else if (r.state == storage::JobState::kSucceeded) {
      ++unreadable;
    } else {
      ++failed;
    }
    if (first_bad == nullptr) first_bad = &child;
  }

  if (cancel_requested) {
    out.state = storage::JobState::kCancelled;
    return out;
  }
  if (not_ok == 0 && !children.empty()) {
    out.state = storage::JobState::kSucceeded;
    return out;
  }
  out.state = storage::JobState::kFailed;
  if (first_bad == nullptr) {
    out.error_code = static_cast<int>(Status::Code::kInternal);
    out.message = "the sweep has no children";
    return out;
  }
  std::string counts;
  auto add = [&counts](int n, const char* what) {
    if (n == 0) return;
    counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(failed, "failed");
  add(cancelled, "cancelled");
  add(unreadable, "succeeded without a readable result");
  out.message = std::to_string(not_ok) + " of " + std::to_string(children.size()) + " points did not succeed (" +
                counts + "); first: point " + std::to_string(first_bad->record.point_index) + " (jobs/" +
                first_bad->record.id + ") ";
  const storage::JobRecord& bad = first_bad->record;
  if (bad.state == storage::JobState::kFailed || bad.state == storage::JobState::kDeadLetter) {
    // A dead-lettered point failed too: its retries ran out (the message says which).
    // A failure always carries a code; a record without one must not read as OK.
    out.error_code = bad.error_code != 0 ? bad.error_code : static_cast<int>(Status::Code::kInternal);
    out.message += (bad.state == storage::JobState::kDeadLetter ? "is dead-lettered: " : "failed: ") + bad.error_message;
  } else if (bad.state == storage::JobState::kCancelled) {
    out.error_code = static_cast<int>(Status::Code::kCancelled);
    out.message += "was cancelled";
  } else {
    out.error_code = static_cast<int>(Status::Code::kCorruption);
    out.message += "has no readable sorting result: " + first_bad->read_error;
  }
  return out;
}

}  // namespace sorter::server
