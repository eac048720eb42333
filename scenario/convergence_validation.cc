#include "scenario/convergence_validation.h"

#include <cmath>
#include <set>

#include "engine/adjust/integrators.h"
#include "scenario/dem_settings_validation.h"
#include "scenario/sorting_validation.h"

namespace sorter::scenario {
namespace {

// The ladder rule: size, each rung in range, strictly monotone (decreasing = steps).
void CheckLadder(Checker& c, const std::string& path, const google::protobuf::RepeatedField<double>& ladder,
                 const Interval& each, const char* unit, bool decreasing) {
  if (ladder.empty()) return;  // the default ladder
  if (ladder.size() < kMinLadderRungs || ladder.size() > kMaxLadderRungs) {
    c.Fail(path, "must hold " + std::to_string(kMinLadderRungs) + " to " + std::to_string(kMaxLadderRungs) +
                     " rungs, got " + std::to_string(ladder.size()));
    return;
  }
  for (int i = 0; i < ladder.size(); ++i) {
    if (!c.Real(Index(path, i), ladder[i], each, unit)) return;
  }
  for (int i = 1; i < ladder.size(); ++i) {
    const bool ok = decreasing ? ladder[i] < ladder[i - 1] : ladder[i] > ladder[i - 1];
    if (!ok) {
      c.Fail(Index(path, i), std::string("must be strictly ") + (decreasing ? "below" : "above") +
                                 " the previous rung (coarsest first), got " + Num(ladder[i]) + " after " +
                                 Num(ladder[i - 1]));
      return;
    }
  }
}

void CheckFlight2D(Checker& c, const std::string& p, const v1::ConvergenceFlight2D& f, const v1::Scenario& s) {
  if (f.has_belt_velocity()) c.Real(Field(p, "belt_velocity"), f.belt_velocity(), OC(0, 10), "m/s");
  if (!f.material().empty()) {
    bool found = false;
    for (const v1::Material& m : s.materials()) found = found || m.name() == f.material();
    if (!found) c.Fail(Field(p, "material"), "must name a scenario material, got \"" + f.material().substr(0, 80) + "\"");
  }
  CheckLadder(c, Field(p, "time_steps"), f.time_steps(), CC(1e-7, 1e-2), "s", true);
  CheckLadder(c, Field(p, "tolerances"), f.tolerances(), CC(1e-13, 1e-1), "", true);
  std::set<std::string> seen;
  for (int i = 0; i < f.integrators_size(); ++i) {
    engine::Integrator integrator;
    if (!engine::ParseIntegrator(f.integrators(i), &integrator)) {
      c.Fail(Index(Field(p, "integrators"), i), "must be one of forward_euler, heun, rk4, dopri45, got \"" +
                                                    f.integrators(i).substr(0, 80) + "\"");
    } else if (!seen.insert(f.integrators(i)).second) {
      c.Fail(Index(Field(p, "integrators"), i), "\"" + f.integrators(i) + "\" repeats");
    }
  }
  if (f.has_activation_duration()) c.Real(Field(p, "activation_duration"), f.activation_duration(), OC(0, 0.1), "s");
  if (f.has_activation_offset()) c.Real(Field(p, "activation_offset"), f.activation_offset(), CC(0, 0.1), "s");
  if (f.has_drag_coefficient()) c.Real(Field(p, "drag_coefficient"), f.drag_coefficient(), OC(0, 10), "");
}

void CheckEjection(Checker& c, const std::string& p, const v1::ConvergenceEjection& e, const v1::Scenario& s) {
  const std::string bp = Field(p, "base");
  if (!e.has_base()) {
    c.Fail(bp, "required: a sorting run with mass_flow 0 and one explicit particle");
  } else {
    CheckSortingRun(c, bp, e.base(), s);
    if (!e.base().has_mass_flow() || e.base().mass_flow() != 0.0) c.Fail(Field(bp, "mass_flow"), "must be 0 (one clump, no feed)");
    if (e.base().particles_size() != 1) {
      c.Fail(Field(bp, "particles"), "must hold exactly 1 particle (the clump flown), got " +
                                         std::to_string(e.base().particles_size()));
    }
  }
  const double flight_time = e.has_flight_time() ? e.flight_time() : 0.08;
  const bool time_ok = !e.has_flight_time() || c.Real(Field(p, "flight_time"), e.flight_time(), OC(0, 1), "s");
  const std::string lp = Field(p, "time_steps");
  CheckLadder(c, lp, e.time_steps(), CC(1e-8, 1e-3), "s", true);
  if (time_ok) {
    for (int i = 0; i < e.time_steps_size(); ++i) {
      const double ratio = flight_time / e.time_steps(i);
      if (std::isfinite(ratio) && std::abs(ratio - std::round(ratio)) > 1e-6 * ratio) {
        c.Fail(Index(lp, i), "must divide flight_time " + Num(flight_time) + " s into whole steps, got " +
                                 Num(e.time_steps(i)) + " s (" + Num(ratio) + " steps)");
        break;
      }
    }
  }
  if (e.has_reference_refinement()) {
    c.Real(Field(p, "reference_refinement"), e.reference_refinement(), CC(2, 64), "");
  }
}

void CheckCollision(Checker& c, const std::string& p, const v1::ConvergenceCollision& k) {
  c.Enum(Field(p, "geometry"), k.geometry(), v1::CollisionGeometry_descriptor(), false);
  if (k.has_radius()) c.Real(Field(p, "radius"), k.radius(), CC(1e-4, 0.1), "m");
  if (k.has_density()) c.Real(Field(p, "density"), k.density(), CC(100, 20000), "kg/m^3");
  if (k.has_impact_velocity()) c.Real(Field(p, "impact_velocity"), k.impact_velocity(), OC(0, 20), "m/s");
  if (k.has_restitution()) c.Real(Field(p, "restitution"), k.restitution(), CC(0.05, 0.95), "");
  // The contact law and time as DemSettings would be checked; the step is the ladder's.
  v1::DemSettings dem;
  *dem.mutable_contact_models() = k.contact_models();
  if (k.has_contact_time()) dem.set_contact_time(k.contact_time());
  dem.set_time_step((k.has_contact_time() ? k.contact_time() : 5e-4) / 20.0);
  CheckDemSettings(c, p, dem);
  CheckLadder(c, Field(p, "steps_per_contact"), k.steps_per_contact(), CC(2, 10000), "", false);
}

void CheckSortingSubject(Checker& c, const std::string& p, const v1::ConvergenceSorting& k, const v1::Scenario& s) {
  const std::string bp = Field(p, "base");
  if (!k.has_base()) {
    c.Fail(bp, "required: the sorting run to repeat at each step");
    return;
  }
  CheckSortingRun(c, bp, k.base(), s);
  const std::string lp = Field(p, "time_steps");
  CheckLadder(c, lp, k.time_steps(), CC(1e-8, 1e-3), "s", true);
  const v1::DemSettings& dem = k.base().dem();
  const double contact_time = dem.has_contact_time() ? dem.contact_time() : 5e-4;
  const double min_steps = dem.has_min_steps_per_contact() ? dem.min_steps_per_contact() : 20.0;
  if (!k.time_steps().empty() && k.time_steps(0) > contact_time / min_steps * (1 + 1e-12)) {
    c.Fail(Index(lp, 0), "must be at most base.dem.contact_time / min_steps_per_contact = " +
                             Num(contact_time / min_steps) + " s, got " + Num(k.time_steps(0)) + " s");
  }
}

}  // namespace

void CheckConvergence(Checker& c, const std::string& p, const v1::ConvergenceRun& run, const v1::Scenario& s) {
  if (run.has_timing_repeats()) c.Int(Field(p, "timing_repeats"), run.timing_repeats(), 1, kMaxTimingRepeats);
  switch (run.subject_case()) {
    case v1::ConvergenceRun::kFlight2D: CheckFlight2D(c, Field(p, "flight_2d"), run.flight_2d(), s); break;
    case v1::ConvergenceRun::kEjection: CheckEjection(c, Field(p, "ejection"), run.ejection(), s); break;
    case v1::ConvergenceRun::kCollision: CheckCollision(c, Field(p, "collision"), run.collision()); break;
    case v1::ConvergenceRun::kSorting: CheckSortingSubject(c, Field(p, "sorting"), run.sorting(), s); break;
    case v1::ConvergenceRun::SUBJECT_NOT_SET:
      c.Fail(Field(p, "subject"), "required: one of flight_2d, ejection, collision, sorting");
      break;
  }
}

}  // namespace sorter::scenario
