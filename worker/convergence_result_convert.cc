#include "worker/convergence_result_convert.h"

namespace sorter::worker {

v1::ConvergenceResult ToConvergenceResult(const engine::convergence::ConvergenceResult& in) {
  v1::ConvergenceResult out;
  out.set_subject(in.subject);
  out.set_reference(in.reference);
  out.set_reference_uncertainty(in.reference_uncertainty);
  for (const auto& r : in.rows) {
    v1::ConvergenceRow* row = out.add_rows();
    row->set_subject(r.subject);
    row->set_quantity(r.quantity);
    row->set_unit(r.unit);
    row->set_integrator(r.integrator);
    row->set_time_step(r.time_step);
    row->set_tolerance(r.tolerance);
    row->set_value(r.value);
    row->set_reference(r.reference);
    row->set_error(r.error);
    row->set_wall_time_seconds(r.wall_time_seconds);
    row->set_steps(r.steps);
    row->set_observed_order(r.observed_order);
    row->set_interval_lo(r.interval_lo);
    row->set_interval_hi(r.interval_hi);
  }
  for (const auto& o : in.orders) {
    v1::ConvergenceOrderRow* row = out.add_orders();
    row->set_subject(o.subject);
    row->set_quantity(o.quantity);
    row->set_integrator(o.integrator);
    row->set_fitted_order(o.fitted_order);
    row->set_formal_order(o.formal_order);
    row->set_rows_fitted(o.rows_fitted);
    row->set_error_floor(o.error_floor);
    row->set_smooth(o.smooth);
    row->set_note(o.note);
  }
  return out;
}

}  // namespace sorter::worker
