#include "engine/runs/convergence/flight_2d_convergence.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/format.h"
#include "engine/runs/convergence/observed_order.h"

namespace sorter::engine::convergence {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

EngineError RunFlight2DConvergence(const Flight2DSubject& s, RunObserver& observer, ConvergenceResult* out) {
  AdjustmentStudyConfig config = s.study;
  config.work_precision.enabled = true;
  if (EngineError e = ValidateAdjustmentStudy(config); !e.ok()) return e;
  if (!(s.activation_duration > 0.0)) return EngineError::Invalid("flight_2d.activation_duration: must be > 0 s");
  if (!(s.activation_offset >= 0.0)) return EngineError::Invalid("flight_2d.activation_offset: must be >= 0 s");
  const auto start = std::chrono::steady_clock::now();
  RunProgress p;
  p.step_count = 1;
  p.detail = "work-precision study of the 2D flight integrators";
  observer.OnProgress(p);
  if (observer.ShouldStop()) return EngineError::Cancelled();

  // The one-row table RunWorkPrecision interpolates in: the initial arrangement at the
  // study's velocity (the particle velocity of a material resting on the belt is the
  // belt velocity, MakeAdjustmentModel), with the subject's pulse.
  const MaterialSpec* material = &config.materials.front();
  for (const MaterialSpec& m : config.materials) {
    if (m.name == config.work_precision.material) material = &m;
  }
  const AdjustmentModel model = MakeAdjustmentModel(config, *material, config.work_precision.belt_velocity);
  AdjustmentRow row;
  row.material = material->name;
  row.belt_velocity = config.work_precision.belt_velocity;
  row.particle_velocity = model.particle_velocity;
  row.activation_duration = s.activation_duration;
  row.activation_offset = s.activation_offset;
  const WorkPrecisionResult wp = RunWorkPrecision(config, {row});

  ConvergenceResult r;
  r.subject = "flight_2d";
  r.reference = Format("Dormand-Prince 5(4) at rtol 1e-12 (checked against RK4 at 2e-7 s), material %s at %g m/s",
                       wp.material.c_str(), wp.belt_velocity);
  r.reference_uncertainty = wp.reference_uncertainty;
  for (const WorkPrecisionRow& w : wp.rows) {
    ConvergenceRow c;
    c.subject = r.subject;
    c.quantity = "end_point";
    c.unit = "m";
    c.integrator = w.integrator;
    c.time_step = w.time_step;
    c.tolerance = w.tolerance;
    c.value = kNaN;
    c.reference = 0.0;
    c.error = w.end_point_error;
    c.wall_time_seconds = w.wall_time_seconds;
    c.steps = w.steps;
    c.observed_order = w.observed_order;  // the study's own, same definition as FillSuccessiveOrders
    c.interval_lo = c.interval_hi = kNaN;
    r.rows.push_back(c);
  }
  const double floor = std::max(10.0 * wp.reference_uncertainty, 1e-11);  // m, round-off of ~0.1 m positions
  r.orders = SummariseOrders(r.rows, [&](const ConvergenceRow& c) {
    OrderSpec spec;
    Integrator i{};
    spec.formal_order = ParseIntegrator(c.integrator, &i) ? IntegratorOrder(i) : kNaN;
    spec.floor = floor;
    spec.note = c.tolerance > 0.0 ? "adaptive: order in the mean step (1 / steps)" : "smooth: events located by bisection";
    return spec;
  });
  r.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::convergence
