#include "engine/runs/convergence/sorting_convergence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/format.h"
#include "engine/runs/convergence/observed_order.h"
#include "engine/sorting/run/sorting_run.h"

namespace sorter::engine::convergence {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Passes the sorting run's progress on as a share of the whole ladder.
class RungObserver : public RunObserver {
 public:
  RungObserver(RunObserver& outer, size_t rung, size_t rungs, std::chrono::steady_clock::time_point start)
      : outer_(outer), rung_(rung), rungs_(rungs), start_(start) {}
  void OnProgress(const RunProgress& inner) override {
    RunProgress p;
    p.step_index = static_cast<long long>(rung_);
    p.step_count = static_cast<long long>(rungs_);
    p.fraction = (rung_ + std::clamp(inner.fraction, 0.0, 1.0)) / rungs_;
    p.detail = Format("sorting rung %zu/%zu: ", rung_ + 1, rungs_) + inner.detail;
    p.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    outer_.OnProgress(p);
  }
  bool ShouldStop() override { return outer_.ShouldStop(); }

 private:
  RunObserver& outer_;
  size_t rung_, rungs_;
  std::chrono::steady_clock::time_point start_;
};

struct RungValues {
  double tnr = kNaN, tnr_lo = kNaN, tnr_hi = kNaN;
  double tpr = kNaN, tpr_lo = kNaN, tpr_hi = kNaN;
  double edge_velocity = kNaN;  // m/s, mean belt-edge v_x of the warm-up
  double wall = 0.0;
  long long steps = 0;
};

RungValues ValuesOf(const sorting::SortingRunResult& result) {
  RungValues v;
  for (const sorting::RateRow& rate : result.rates) {
    if (rate.particle_class == "reject") {
      v.tnr = rate.rate, v.tnr_lo = rate.rate_lo, v.tnr_hi = rate.rate_hi;
    } else if (rate.particle_class == "accept") {
      v.tpr = rate.rate, v.tpr_lo = rate.rate_lo, v.tpr_hi = rate.rate_hi;
    }
  }
  v.edge_velocity = result.summary.measured_particle_velocity;
  v.wall = result.summary.wall_time_seconds;
  v.steps = result.summary.steps;
  return v;
}

}  // namespace

EngineError RunSortingConvergence(const SortingSubject& s, RunObserver& observer, ConvergenceResult* out) {
  if (s.time_steps.size() < 2) return EngineError::Invalid("sorting.time_steps: at least 2 steps");
  const auto start = std::chrono::steady_clock::now();
  std::vector<RungValues> rungs;
  for (size_t k = 0; k < s.time_steps.size(); ++k) {
    sorting::SortingRunConfig c = s.sorting;
    c.dem.time_step = s.time_steps[k];
    RungObserver rung(observer, k, s.time_steps.size(), start);
    sorting::SortingRunResult result;
    if (EngineError e = sorting::RunSorting(c, rung, &result); !e.ok()) {
      e.message = Format("sorting rung dt=%g s: ", s.time_steps[k]) + e.message;
      return e;
    }
    rungs.push_back(ValuesOf(result));
  }
  const size_t finest = static_cast<size_t>(
      std::min_element(s.time_steps.begin(), s.time_steps.end()) - s.time_steps.begin());
  const RungValues& ref = rungs[finest];

  ConvergenceResult r;
  r.subject = "sorting";
  r.reference = Format("the run at the finest step, %g s", s.time_steps[finest]);
  struct Quantity {
    const char* name;
    const char* unit;
    double RungValues::*value, RungValues::*lo, RungValues::*hi;
  };
  const Quantity quantities[] = {
      {"tnr", "1", &RungValues::tnr, &RungValues::tnr_lo, &RungValues::tnr_hi},
      {"tpr", "1", &RungValues::tpr, &RungValues::tpr_lo, &RungValues::tpr_hi},
      {"edge_velocity", "m/s", &RungValues::edge_velocity, nullptr, nullptr},
  };
  for (const Quantity& q : quantities) {
    if (!std::isfinite(ref.*q.value)) continue;  // e.g. no reject particles in the feed
    for (size_t k = 0; k < rungs.size(); ++k) {
      ConvergenceRow row;
      row.subject = r.subject;
      row.quantity = q.name;
      row.unit = q.unit;
      row.integrator = "velocity_verlet_drag_relaxation";
      row.time_step = s.time_steps[k];
      row.value = rungs[k].*q.value;
      row.reference = ref.*q.value;
      row.error = std::abs(row.value - row.reference);
      row.wall_time_seconds = rungs[k].wall;
      row.steps = rungs[k].steps;
      row.interval_lo = q.lo ? rungs[k].*q.lo : kNaN;
      row.interval_hi = q.hi ? rungs[k].*q.hi : kNaN;
      r.rows.push_back(row);
    }
  }
  FillSuccessiveOrders(&r.rows);
  r.orders = SummariseOrders(r.rows, [](const ConvergenceRow& row) {
    OrderSpec spec;
    spec.formal_order = kNaN;
    spec.smooth = false;
    spec.floor = 1e-12 * std::max(1.0, std::abs(row.reference));
    spec.note = "counts of particles through contacts and jets: no order expected; compare the error with the "
                "Wilson interval";
    return spec;
  });
  r.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::convergence
