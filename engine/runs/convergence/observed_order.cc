#include "engine/runs/convergence/observed_order.h"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace sorter::engine::convergence {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Key = std::pair<std::string, std::string>;  // quantity, integrator (one subject per table)
Key KeyOf(const ConvergenceRow& r) { return {r.subject + "/" + r.quantity, r.integrator}; }

}  // namespace

double RowKnob(const ConvergenceRow& row) {
  if (row.tolerance > 0.0) return row.steps > 0 ? 1.0 / static_cast<double>(row.steps) : kNaN;
  return row.time_step;
}

void FillSuccessiveOrders(std::vector<ConvergenceRow>* rows) {
  std::map<Key, const ConvergenceRow*> previous;
  for (ConvergenceRow& r : *rows) {
    r.observed_order = kNaN;
    auto it = previous.find(KeyOf(r));
    if (it != previous.end()) {
      const ConvergenceRow& p = *it->second;
      const double h0 = RowKnob(p), h1 = RowKnob(r);
      if (p.error > 0.0 && r.error > 0.0 && h0 > 0.0 && h1 > 0.0 && h0 != h1) {
        r.observed_order = std::log(p.error / r.error) / std::log(h0 / h1);
      }
    }
    previous[KeyOf(r)] = &r;
  }
}

double FitOrder(const std::vector<const ConvergenceRow*>& rows, double floor, int* fitted) {
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  int n = 0;
  for (const ConvergenceRow* r : rows) {
    const double h = RowKnob(*r);
    if (!(r->error > floor) || !std::isfinite(r->error) || !(h > 0.0)) continue;
    const double x = std::log(h), y = std::log(r->error);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (fitted) *fitted = n;
  const double denominator = n * sxx - sx * sx;
  if (n < 2 || !(std::abs(denominator) > 0.0)) return kNaN;
  return (n * sxy - sx * sy) / denominator;
}

std::vector<ConvergenceOrderRow> SummariseOrders(const std::vector<ConvergenceRow>& rows,
                                                 const std::function<OrderSpec(const ConvergenceRow&)>& spec_of) {
  std::vector<Key> order;
  std::map<Key, std::vector<const ConvergenceRow*>> by;
  for (const ConvergenceRow& r : rows) {
    auto [it, inserted] = by.try_emplace(KeyOf(r));
    if (inserted) order.push_back(KeyOf(r));
    it->second.push_back(&r);
  }
  std::vector<ConvergenceOrderRow> out;
  for (const Key& k : order) {
    const std::vector<const ConvergenceRow*>& group = by[k];
    const OrderSpec spec = spec_of(*group.front());
    ConvergenceOrderRow o;
    o.subject = group.front()->subject;
    o.quantity = group.front()->quantity;
    o.integrator = group.front()->integrator;
    o.fitted_order = FitOrder(group, spec.floor, &o.rows_fitted);
    o.formal_order = spec.formal_order;
    o.error_floor = spec.floor;
    o.smooth = spec.smooth;
    o.note = spec.note;
    out.push_back(o);
  }
  return out;
}

}  // namespace sorter::engine::convergence
