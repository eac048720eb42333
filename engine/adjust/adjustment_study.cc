#include "engine/adjust/adjustment_study.h"
#include "engine/core/format.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace sorter::engine {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

GeometryDelta GeometryFromGenome(const Genome& g) { return {g[0], g[1], g[2], g[3]}; }
Timing TimingFromGenome(const Genome& g) { return {g[0], g[1]}; }

bool Finite(double v) { return std::isfinite(v); }

// Runs one optimiser stage, reporting progress and honouring cancellation.
class StageRunner {
 public:
  StageRunner(const AdjustmentStudyConfig& config, RunObserver& observer, Clock::time_point start, long long units)
      : config_(config), observer_(observer), start_(start), units_(units) {}

  GaResult Run(const BatchObjective& objective, const Genome& lo, const Genome& hi, uint64_t seed,
               const std::vector<Genome>& warm, long long unit, const std::string& label) {
    return MinimizeGa(objective, lo, hi, config_.ga, seed, warm, [&](int gen, double best) {
      RunProgress p;
      p.step_index = unit;
      p.step_count = units_;
      p.fraction = (unit + std::min(1.0, static_cast<double>(gen) / config_.ga.max_generations)) / units_;
      p.detail = Format("%s gen %d best %.4g", label.c_str(), gen, best);
      p.elapsed_seconds = Seconds(start_);
      observer_.OnProgress(p);
      return observer_.ShouldStop();
    });
  }

 private:
  const AdjustmentStudyConfig& config_;
  RunObserver& observer_;
  Clock::time_point start_;
  long long units_;
};

}  // namespace

AdjustmentStudyConfig DefaultAdjustmentStudyConfig() { return AdjustmentStudyConfig{}; }

AdjustmentModel MakeAdjustmentModel(const AdjustmentStudyConfig& c, const MaterialSpec& material,
                                    double belt_velocity) {
  AdjustmentModel m;
  m.jet = TwinJet(c.jet);
  m.field = c.field;
  m.physics = c.physics;
  m.integration = WithDefaultTimeStep(c).integration;
  m.nozzle = c.nozzle;
  m.reject = c.reject;
  m.accept = c.accept;
  m.weights = c.weights;
  m.penalties = c.penalties;
  m.target_outlet_distance = c.target_outlet_distance;
  m.clearance = c.clearance;
  m.opening_margin = c.opening_margin;
  m.particles = FlightParticles(RepresentativeParticles(material));
  m.particle_velocity = ParticleVelocity(material, belt_velocity);
  m.start_height = c.start_height;
  return m;
}

GeometryDelta DeltaOf(const AdjustmentRow& r) { return {r.d_alpha_deg, r.d_beta_deg, r.d_x_c, r.d_x_n}; }
Timing TimingOf(const AdjustmentRow& r) { return {r.activation_duration, r.activation_offset}; }

EngineError ValidateAdjustmentStudy(const AdjustmentStudyConfig& c) {
  if (c.materials.empty()) return EngineError::Invalid("materials: at least one material is required");
  for (size_t i = 0; i < c.materials.size(); ++i) {
    const MaterialSpec& m = c.materials[i];
    const std::string at = Format("materials[%zu]", i);
    if (m.representatives.empty()) {
      if (!(m.mass_min > 0.0 && m.mass_max >= m.mass_min && Finite(m.mass_max)))
        return EngineError::Invalid(at + ": need 0 < mass_min <= mass_max");
      if (!(m.projection_area_min > 0.0 && m.projection_area_max >= m.projection_area_min &&
            Finite(m.projection_area_max)))
        return EngineError::Invalid(at + ": need 0 < projection_area_min <= projection_area_max");
      if (!(m.area_orientation_ratio >= 1.0)) return EngineError::Invalid(at + ": area_orientation_ratio must be >= 1");
      if (m.mass_count < 1) return EngineError::Invalid(at + ": mass_count must be >= 1");
    }
    for (const auto& r : m.representatives) {
      if (!(r.mass > 0.0 && r.projection_area_min > 0.0 && r.projection_area_max >= r.projection_area_min))
        return EngineError::Invalid(at + ": representative particles need mass > 0 and 0 < area_min <= area_max");
    }
  }
  if (c.belt_velocities.empty()) return EngineError::Invalid("belt_velocities: at least one is required");
  for (double v : c.belt_velocities) {
    if (!(v > 0.0 && Finite(v))) return EngineError::Invalid("belt_velocities: each must be > 0 and finite");
  }
  if (!(c.integration.time_step >= 0.0) || !Finite(c.integration.time_step))
    return EngineError::Invalid("integration.time_step must be > 0 (or 0 for the default step)");
  if (c.ga.population < 4 || c.ga.max_generations < 1) return EngineError::Invalid("ga: population >= 4, generations >= 1");
  return EngineError::Ok();
}

namespace {

// Real-axis stability limit of h*lambda of an explicit method; 0 for the adaptive one.
double StabilityLimit(Integrator integrator) {
  switch (integrator) {
    case Integrator::kForwardEuler: return 2.0;
    case Integrator::kHeun: return 2.0;
    case Integrator::kRungeKutta4: return 2.785;
    case Integrator::kDormandPrince45: return 0.0;  // step control adapts
  }
  return 0.0;
}

// The shortest drag relaxation time of any flight particle at the jet's largest slip speed.
double ShortestRelaxationTime(const AdjustmentStudyConfig& c) {
  const double slip = JetSlice2D(TwinJet(c.jet), JetPose::FromAngle(0.0, 0.0, 0.0), c.field).MaxSpeed();
  double shortest = std::numeric_limits<double>::infinity();
  for (const MaterialSpec& m : c.materials) {
    for (const Particle2D& p : FlightParticles(RepresentativeParticles(m))) {
      if (!(p.mass > 0.0 && p.area > 0.0)) continue;  // not yet validated (a cost estimate); no step limit
      // d(k|w|w)/dw = 2k|w|: the relaxation rate of quadratic drag at slip speed |w|.
      const double rate = c.physics.air_density * c.physics.drag_coefficient * p.area * slip / p.mass;
      shortest = std::min(shortest, 1.0 / rate);
    }
  }
  return shortest;
}

}  // namespace

double StableTimeStep(const AdjustmentStudyConfig& c) {
  const double limit = StabilityLimit(c.integration.integrator);
  if (limit <= 0.0) return std::numeric_limits<double>::infinity();
  // A margin of 2 below the limit keeps the damping of the drag mode accurate, not just bounded.
  return 0.5 * limit * ShortestRelaxationTime(c);
}

double DefaultTimeStep(const AdjustmentStudyConfig& c) {
  const double stable = StableTimeStep(c);
  if (!(stable < kDefaultMaxTimeStep) || !(stable > 0.0)) return kDefaultMaxTimeStep;
  // Round down to 1, 2 or 5 times a power of ten, so that the step reads well in a table.
  const double decade = std::pow(10.0, std::floor(std::log10(stable)));
  for (double mantissa : {5.0, 2.0, 1.0}) {
    if (mantissa * decade <= stable) return mantissa * decade;
  }
  return decade;
}

EngineError CheckStepStability(const AdjustmentStudyConfig& c) {
  const double safe = StableTimeStep(c);
  if (c.integration.time_step > safe) {
    return EngineError::Numerical(Format(
        "integration.time_step = %.3g s is unstable for %s: the lightest particle relaxes to the jet's speed "
        "in %.3g s; use a time step of at most %.3g s, or the adaptive integrator",
        c.integration.time_step, IntegratorName(c.integration.integrator), ShortestRelaxationTime(c), safe));
  }
  return EngineError::Ok();
}

AdjustmentStudyConfig WithDefaultTimeStep(AdjustmentStudyConfig c) {
  if (c.integration.time_step == 0.0) c.integration.time_step = DefaultTimeStep(c);
  return c;
}

EngineError RunAdjustmentStudy(const AdjustmentStudyConfig& given, RunObserver& observer,
                               AdjustmentStudyResult* out) {
  if (EngineError e = ValidateAdjustmentStudy(given); !e.ok()) return e;
  const AdjustmentStudyConfig config = WithDefaultTimeStep(given);
  if (EngineError e = CheckStepStability(config); !e.ok()) return e;
  const Clock::time_point start = Clock::now();
  const int threads = config.threads > 0 ? config.threads : omp_get_max_threads();
  std::vector<double> velocities = config.belt_velocities;
  std::sort(velocities.begin(), velocities.end());

  const long long units = static_cast<long long>(config.materials.size() * velocities.size() * 2) +
                          (config.work_precision.enabled ? 1 : 0);
  StageRunner runner(config, observer, start, units);
  AdjustmentStudyResult result;
  result.threads = threads;
  long long unit = 0;

  const GeometryBounds& gb = config.geometry_bounds;
  const Genome geo_lo{gb.d_alpha_deg.lo, gb.d_beta_deg.lo, gb.d_x_c.lo, gb.d_x_n.lo};
  const Genome geo_hi{gb.d_alpha_deg.hi, gb.d_beta_deg.hi, gb.d_x_c.hi, gb.d_x_n.hi};
  const TimingBounds& tb = config.timing_bounds;
  const Genome tim_lo{tb.duration.lo, tb.offset.lo};
  const Genome tim_hi{tb.duration.hi, tb.offset.hi};

  for (size_t mi = 0; mi < config.materials.size(); ++mi) {
    const MaterialSpec& material = config.materials[mi];
    result.particles.push_back({material.name, RepresentativeParticles(material)});
    std::vector<Genome> warm_geometry, warm_timing;
    for (size_t vi = 0; vi < velocities.size(); ++vi) {
      const double v = velocities[vi];
      const AdjustmentModel model = MakeAdjustmentModel(config, material, v);
      const std::string label = Format("%s v=%.2f m/s", material.name.c_str(), v);

      // O.1: geometry with the jet permanently open.
      const BatchObjective geometry_objective = [&](const std::vector<Genome>& pop, std::vector<double>* values) {
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4)
        for (size_t i = 0; i < pop.size(); ++i) {
          (*values)[i] = EvaluateGeometry(model, PlaceSorter(model, GeometryFromGenome(pop[i]))).objective;
        }
      };
      const GaResult geo = runner.Run(geometry_objective, geo_lo, geo_hi, MixSeed(config.seed, mi * 1000 + vi * 2),
                                      warm_geometry, unit++, label + " O.1");
      if (geo.stopped) return EngineError::Cancelled();
      warm_geometry = geo.final_population;
      const GeometryDelta delta = GeometryFromGenome(geo.best);
      const PlacedSorter placed = PlaceSorter(model, delta);
      const Evaluation geo_eval = EvaluateGeometry(model, placed);

      // O.2: timing on that geometry.
      const BatchObjective timing_objective = [&](const std::vector<Genome>& pop, std::vector<double>* values) {
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4)
        for (size_t i = 0; i < pop.size(); ++i) {
          (*values)[i] = EvaluateTiming(model, placed, TimingFromGenome(pop[i])).objective;
        }
      };
      const GaResult tim = runner.Run(timing_objective, tim_lo, tim_hi, MixSeed(config.seed, mi * 1000 + vi * 2 + 1),
                                      warm_timing, unit++, label + " O.2");
      if (tim.stopped) return EngineError::Cancelled();
      warm_timing = tim.final_population;
      const Timing timing = TimingFromGenome(tim.best);
      const Evaluation tim_eval = EvaluateTiming(model, placed, timing);
      if (geo_eval.numerical_failure || tim_eval.numerical_failure || !Finite(geo.best_value) ||
          !Finite(tim.best_value)) {
        const Evaluation& bad = geo_eval.numerical_failure ? geo_eval : tim_eval;
        if (bad.failed_particle < 0) {
          return EngineError::Numerical(
              Format("%s: the optimiser's objective is not finite; reduce the time step", label.c_str()));
        }
        const Particle2D& p = model.particles[static_cast<size_t>(bad.failed_particle)];
        return EngineError::Numerical(Format(
            "%s: the flight of representative particle %d (%.3g kg, %.3g m^2) met NaN/Inf at t = %.4g s after the "
            "belt edge (%s); reduce the time step",
            label.c_str(), bad.failed_particle, p.mass, p.area, bad.failure_time,
            geo_eval.numerical_failure ? "O.1, jet permanently open" : "O.2, pulsed jet"));
      }

      AdjustmentRow row;
      row.material = material.name;
      row.belt_velocity = v;
      row.particle_velocity = model.particle_velocity;
      row.d_alpha_deg = delta.d_alpha_deg;
      row.d_beta_deg = delta.d_beta_deg;
      row.d_x_c = delta.d_x_c;
      row.d_x_n = delta.d_x_n;
      row.alpha_deg = placed.reject.opening_angle_deg;
      row.beta_deg = placed.nozzle.jet_angle_deg;
      row.x_c = placed.reject.x;
      row.x_n = placed.nozzle.x;
      row.activation_duration = timing.duration;
      row.activation_offset = timing.offset;
      row.edge_x = placed.edge_x;
      row.activation_x = model.particle_velocity * timing.offset + placed.edge_x;
      row.accept_x = placed.accept_x;
      row.objective_geometry = geo_eval.objective;
      row.objective_timing = tim_eval.objective;
      row.term_distance = geo_eval.term_distance;
      row.term_crossing = geo_eval.term_crossing;
      row.term_angle = geo_eval.term_angle;
      row.deflection_angle_deg = MeanDeflectionAngleDeg(model, FlyAll(model, placed, &timing));
      row.particle_count = static_cast<int>(model.particles.size());
      row.hits_geometry = geo_eval.crossed;
      row.hits_timing = tim_eval.in_window;
      row.generations_geometry = geo.generations;
      row.generations_timing = tim.generations;
      row.evaluations = geo.evaluations + tim.evaluations;
      result.rows.push_back(row);
    }
  }

  if (config.work_precision.enabled) {
    RunProgress p;
    p.step_index = unit;
    p.step_count = units;
    p.fraction = static_cast<double>(unit) / units;
    p.detail = "work-precision study of the flight integrators";
    p.elapsed_seconds = Seconds(start);
    observer.OnProgress(p);
    if (observer.ShouldStop()) return EngineError::Cancelled();
    result.work_precision = RunWorkPrecision(config, result.rows);
  }
  result.wall_time_seconds = Seconds(start);
  *out = std::move(result);
  return EngineError::Ok();
}

WorkPrecisionResult RunWorkPrecision(const AdjustmentStudyConfig& given, const std::vector<AdjustmentRow>& rows) {
  const AdjustmentStudyConfig config = WithDefaultTimeStep(given);  // the adaptive rows start from its step
  const WorkPrecisionConfig& wp = config.work_precision;
  const MaterialSpec* material = &config.materials.front();
  for (const auto& m : config.materials) {
    if (m.name == wp.material) material = &m;
  }
  AdjustmentModel model = MakeAdjustmentModel(config, *material, wp.belt_velocity);
  const AdjustmentRow row = InterpolateAdjustment(rows, material->name, model.particle_velocity);
  const PlacedSorter placed = PlaceSorter(model, DeltaOf(row));
  const Timing timing = TimingOf(row);

  WorkPrecisionResult out;
  out.material = material->name;
  out.belt_velocity = wp.belt_velocity;
  out.particle_velocity = model.particle_velocity;

  auto fly = [&](const IntegrationSettings& s) {
    AdjustmentModel m = model;
    m.integration = s;
    return FlyAll(m, placed, &timing);
  };
  auto distance = [](const std::vector<FlightResult>& a, const std::vector<FlightResult>& b) {
    double worst = 0.0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i].position - b[i].position).norm());
    return worst;
  };

  IntegrationSettings ref_settings{Integrator::kDormandPrince45, 1e-5, 1e-12, 1e-14};
  const std::vector<FlightResult> reference = fly(ref_settings);
  IntegrationSettings check_settings{Integrator::kRungeKutta4, 2e-7, 0.0, 0.0};
  out.reference_uncertainty = distance(reference, fly(check_settings));

  for (Integrator integrator : wp.integrators) {
    const bool adaptive = integrator == Integrator::kDormandPrince45;
    const std::vector<double>& ladder = adaptive ? wp.tolerances : wp.time_steps;
    double prev_error = 0.0, prev_knob = 0.0;
    for (size_t k = 0; k < ladder.size(); ++k) {
      IntegrationSettings s;
      s.integrator = integrator;
      s.time_step = adaptive ? config.integration.time_step : ladder[k];
      s.relative_tolerance = adaptive ? ladder[k] : 0.0;
      s.absolute_tolerance = adaptive ? ladder[k] * 1e-3 : 0.0;
      std::vector<FlightResult> flights;
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0; r < std::max(1, wp.timing_repeats); ++r) {
        const Clock::time_point t0 = Clock::now();
        flights = fly(s);
        best = std::min(best, Seconds(t0));
      }
      WorkPrecisionRow w;
      w.integrator = IntegratorName(integrator);
      w.time_step = s.time_step;
      w.tolerance = s.relative_tolerance;
      w.end_point_error = distance(flights, reference);
      w.wall_time_seconds = best;
      for (const auto& f : flights) w.steps += f.steps;
      // Fixed steps: order in h. Adaptive: order in the number of steps (error ~ N^-p).
      const double knob = adaptive ? static_cast<double>(w.steps) : s.time_step;
      w.observed_order = std::numeric_limits<double>::quiet_NaN();
      if (k > 0 && prev_error > 0.0 && w.end_point_error > 0.0 && knob != prev_knob) {
        w.observed_order = std::log(prev_error / w.end_point_error) /
                           std::log(adaptive ? knob / prev_knob : prev_knob / knob);
      }
      w.seed_setting = integrator == Integrator::kForwardEuler && std::abs(s.time_step - 1e-4) < 1e-12;
      prev_error = w.end_point_error;
      prev_knob = knob;
      out.rows.push_back(w);
    }
  }
  return out;
}

}  // namespace sorter::engine
