#include "scenario/convergence_convert.h"

#include "scenario/dem_settings_convert.h"
#include "scenario/scenario_convert.h"
#include "scenario/sorting_convert.h"

namespace sorter::scenario {
namespace {

namespace cv = engine::convergence;

template <class Repeated>
std::vector<double> LadderOr(const Repeated& given, const std::vector<double>& fallback) {
  return given.empty() ? fallback : std::vector<double>(given.begin(), given.end());
}

template <class Repeated>
void SetLadder(const std::vector<double>& ladder, Repeated* out) {
  out->Clear();
  for (double v : ladder) out->Add(v);
}

bool SortingBase(const v1::Scenario& scenario, const v1::SortingRun& base, engine::sorting::SortingRunConfig* out,
                 std::string* error) {
  v1::Scenario as_sorting = scenario;
  *as_sorting.mutable_sorting_run() = base;
  return ToSortingRunConfig(as_sorting, out, error);
}

bool ToFlight2D(const v1::Scenario& scenario, const v1::ConvergenceFlight2D& f, cv::Flight2DSubject* out,
                std::string* error) {
  v1::Scenario as_adjustment = scenario;
  v1::AdjustmentRun* a = as_adjustment.mutable_adjustment();
  if (f.has_drag_coefficient()) a->set_drag_coefficient(f.drag_coefficient());
  v1::WorkPrecisionStudy* wp = a->mutable_work_precision();
  wp->set_enabled(true);
  if (f.has_belt_velocity()) wp->set_belt_velocity(f.belt_velocity());
  wp->set_material(f.material());
  SetLadder(std::vector<double>(f.time_steps().begin(), f.time_steps().end()), wp->mutable_time_steps());
  SetLadder(std::vector<double>(f.tolerances().begin(), f.tolerances().end()), wp->mutable_tolerances());
  if (!ToAdjustmentStudyConfig(as_adjustment, &out->study, error)) return false;
  if (f.integrators_size() > 0) {
    out->study.work_precision.integrators.clear();
    for (const std::string& name : f.integrators()) {
      engine::Integrator i;
      if (!engine::ParseIntegrator(name, &i)) {
        *error = "convergence.flight_2d.integrators: unknown integrator \"" + name + "\"";
        return false;
      }
      out->study.work_precision.integrators.push_back(i);
    }
  }
  if (f.has_activation_duration()) out->activation_duration = f.activation_duration();
  if (f.has_activation_offset()) out->activation_offset = f.activation_offset();
  return true;
}

bool ToEjection(const v1::Scenario& scenario, const v1::ConvergenceEjection& e, cv::EjectionSubject* out,
                std::string* error) {
  if (!SortingBase(scenario, e.base(), &out->sorting, error)) return false;
  if (out->sorting.particles.size() != 1) {
    *error = "convergence.ejection.base.particles: exactly 1 particle (the clump flown) is required";
    return false;
  }
  out->material = out->sorting.particles[0].material;
  out->template_index = out->sorting.particles[0].template_index;
  if (e.has_flight_time()) out->flight_time = e.flight_time();
  out->time_steps = LadderOr(e.time_steps(), out->time_steps);
  if (e.has_reference_refinement()) out->reference_refinement = e.reference_refinement();
  return true;
}

bool ToCollision(const v1::ConvergenceCollision& k, cv::CollisionSubject* out, std::string* error) {
  out->geometry = k.geometry() == v1::COLLISION_GEOMETRY_SPHERE_PLATE ? cv::CollisionGeometry::kSpherePlate
                                                                      : cv::CollisionGeometry::kSphereSphere;
  if (k.has_radius()) out->radius = k.radius();
  if (k.has_density()) out->density = k.density();
  if (k.has_impact_velocity()) out->impact_velocity = k.impact_velocity();
  if (k.has_restitution()) out->restitution = k.restitution();
  v1::DemSettings dem;
  *dem.mutable_contact_models() = k.contact_models();
  if (k.has_contact_time()) dem.set_contact_time(k.contact_time());
  if (!ToDemSettings(dem, &out->dem, error)) {
    *error = "convergence.collision: " + *error;
    return false;
  }
  out->steps_per_contact = LadderOr(k.steps_per_contact(), out->steps_per_contact);
  return true;
}

}  // namespace

bool ToConvergenceConfig(const v1::Scenario& scenario, cv::ConvergenceConfig* out, std::string* error) {
  if (scenario.run_case() != v1::Scenario::kConvergence) {
    *error = "scenario.run: not a convergence run";
    return false;
  }
  const v1::ConvergenceRun& run = scenario.convergence();
  cv::ConvergenceConfig c;
  if (run.has_timing_repeats()) c.timing_repeats = static_cast<int>(run.timing_repeats());
  bool ok = true;
  switch (run.subject_case()) {
    case v1::ConvergenceRun::kFlight2D:
      c.subject = cv::Subject::kFlight2D;
      ok = ToFlight2D(scenario, run.flight_2d(), &c.flight_2d, error);
      c.flight_2d.study.work_precision.timing_repeats = c.timing_repeats;
      break;
    case v1::ConvergenceRun::kEjection:
      c.subject = cv::Subject::kEjection;
      ok = ToEjection(scenario, run.ejection(), &c.ejection, error);
      break;
    case v1::ConvergenceRun::kCollision:
      c.subject = cv::Subject::kCollision;
      ok = ToCollision(run.collision(), &c.collision, error);
      break;
    case v1::ConvergenceRun::kSorting:
      c.subject = cv::Subject::kSorting;
      ok = SortingBase(scenario, run.sorting().base(), &c.sorting.sorting, error);
      c.sorting.time_steps = LadderOr(run.sorting().time_steps(), c.sorting.time_steps);
      break;
    case v1::ConvergenceRun::SUBJECT_NOT_SET:
      *error = "scenario.convergence.subject: required";
      return false;
  }
  if (!ok) return false;
  *out = std::move(c);
  return true;
}

v1::Scenario FromConvergenceConfig(const cv::ConvergenceConfig& c, const v1::Scenario& original) {
  v1::Scenario s = original;
  v1::ConvergenceRun* run = s.mutable_convergence();
  run->set_timing_repeats(static_cast<uint32_t>(c.timing_repeats));
  switch (c.subject) {
    case cv::Subject::kFlight2D: {
      v1::ConvergenceFlight2D* f = run->mutable_flight_2d();
      const engine::WorkPrecisionConfig& wp = c.flight_2d.study.work_precision;
      f->set_belt_velocity(wp.belt_velocity);
      SetLadder(wp.time_steps, f->mutable_time_steps());
      SetLadder(wp.tolerances, f->mutable_tolerances());
      f->clear_integrators();
      for (engine::Integrator i : wp.integrators) f->add_integrators(engine::IntegratorName(i));
      f->set_activation_duration(c.flight_2d.activation_duration);
      f->set_activation_offset(c.flight_2d.activation_offset);
      f->set_drag_coefficient(c.flight_2d.study.physics.drag_coefficient);
      break;
    }
    case cv::Subject::kEjection: {
      v1::ConvergenceEjection* e = run->mutable_ejection();
      *e->mutable_base() = FromSortingRunConfig(c.ejection.sorting, original).sorting_run();
      e->set_flight_time(c.ejection.flight_time);
      SetLadder(c.ejection.time_steps, e->mutable_time_steps());
      e->set_reference_refinement(c.ejection.reference_refinement);
      break;
    }
    case cv::Subject::kCollision: {
      v1::ConvergenceCollision* k = run->mutable_collision();
      const cv::CollisionSubject& in = c.collision;
      k->set_geometry(in.geometry == cv::CollisionGeometry::kSpherePlate ? v1::COLLISION_GEOMETRY_SPHERE_PLATE
                                                                         : v1::COLLISION_GEOMETRY_SPHERE_SPHERE);
      k->set_radius(in.radius);
      k->set_density(in.density);
      k->set_impact_velocity(in.impact_velocity);
      k->set_restitution(in.restitution);
      const v1::DemSettings dem = FromDemSettings(in.dem);
      *k->mutable_contact_models() = dem.contact_models();
      k->set_contact_time(in.dem.contact_time);
      SetLadder(in.steps_per_contact, k->mutable_steps_per_contact());
      break;
    }
    case cv::Subject::kSorting: {
      v1::ConvergenceSorting* k = run->mutable_sorting();
      *k->mutable_base() = FromSortingRunConfig(c.sorting.sorting, original).sorting_run();
      SetLadder(c.sorting.time_steps, k->mutable_time_steps());
      break;
    }
  }
  return s;
}

}  // namespace sorter::scenario
