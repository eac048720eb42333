// The adjustment run (PHYSICS.md §6): for every material and belt velocity, stage O.1
// (geometry, jet permanently open) then stage O.2 (timing on that geometry), each a seeded
// genetic algorithm warm-started from the previous velocity's final population; then the
// work-precision study of the flight integrators at one velocity.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/adjust/adjustment_table.h"
#include "engine/adjust/genetic_algorithm.h"
#include "engine/adjust/objective.h"
#include "engine/adjust/representative_particles.h"
#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/fluid/twin_jet.h"

namespace sorter::engine {

struct Range {
  double lo = 0.0, hi = 0.0;
};

struct GeometryBounds {
  Range d_alpha_deg{-40.0, 40.0};
  Range d_beta_deg{-25.0, 30.0};
  Range d_x_c{-0.08, 0.30};   // m
  Range d_x_n{-0.03, 0.10};   // m
};

struct TimingBounds {
  Range duration{0.1e-3, 30e-3};  // s
  Range offset{0.0, 50e-3};       // s
};

struct WorkPrecisionConfig {
  bool enabled = true;
  double belt_velocity = 1.1;      // m/s; the table is interpolated there
  std::string material;            // empty = the first material
  std::vector<double> time_steps{1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5};  // s
  std::vector<double> tolerances{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};         // relative
  std::vector<Integrator> integrators{Integrator::kForwardEuler, Integrator::kHeun, Integrator::kRungeKutta4,
                                      Integrator::kDormandPrince45};
  int timing_repeats = 5;          // best-of-N wall time
};

struct AdjustmentStudyConfig {
  TwinJetConfig jet;
  // The imported single-nozzle field a sorting run blows instead of the analytic jet; the 2D
  // model then flies its y = 0 slice (twin_jet.h). Null = the analytic `jet`.
  std::shared_ptr<const fluid::SingleNozzleField> field;
  FlightPhysics physics;
  // RK4; time_step 0 = DefaultTimeStep: 1 ms, or the stable step when that is smaller (the
  // service spells it out in the effective scenario). The work-precision study shows RK4 at
  // 1 ms 50x more accurate than the seed's forward Euler at 0.1 ms, at half the cost, for
  // particles that allow it; the seed's setting stays available.
  IntegrationSettings integration{Integrator::kRungeKutta4, 0.0, 1e-6, 1e-9};
  NozzlePlacement nozzle;
  RejectContainerPlacement reject;
  AcceptContainerPlacement accept;
  std::vector<MaterialSpec> materials;
  std::vector<double> belt_velocities{0.9, 1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.3, 2.5, 2.7, 2.9};  // m/s
  ObjectiveWeights weights;
  ObjectivePenalties penalties;
  double target_outlet_distance = 0.03;  // m
  double clearance = 0.005;              // m
  double start_height = 0.0;             // m, centre of mass above the belt at the edge (objective.h)
  double opening_margin = 0.005;         // m
  GeometryBounds geometry_bounds;
  TimingBounds timing_bounds;
  GaConfig ga;
  uint64_t seed = 1;
  WorkPrecisionConfig work_precision;
  int threads = 0;                       // 0 = all cores
};

AdjustmentStudyConfig DefaultAdjustmentStudyConfig();

struct WorkPrecisionRow {
  std::string integrator;
  double time_step = 0.0;          // s (first trial step for the adaptive one)
  double tolerance = 0.0;          // relative tolerance (adaptive only, else 0)
  double end_point_error = 0.0;    // m, largest distance of the 12 crossing points from the reference
  double wall_time_seconds = 0.0;  // all 12 flights, best of N
  long long steps = 0;             // integrator steps, all 12 flights
  double observed_order = 0.0;     // against the previous, coarser row of this integrator; NaN for the first
  bool seed_setting = false;       // forward Euler at 1e-4 s
};

struct WorkPrecisionResult {
  std::string material;
  double belt_velocity = 0.0, particle_velocity = 0.0;
  double reference_uncertainty = 0.0;  // m, reference vs an independent fine RK4 run
  std::vector<WorkPrecisionRow> rows;
};

struct MaterialParticles {
  std::string material;
  std::vector<RepresentativeParticle> particles;
};

struct AdjustmentStudyResult {
  std::vector<AdjustmentRow> rows;          // material-major, ascending belt velocity
  std::vector<MaterialParticles> particles;
  WorkPrecisionResult work_precision;
  int threads = 1;
  double wall_time_seconds = 0.0;
};

// Engine-side sanity check (the service validates fields before this; this is the last
// line of defence for direct callers).
EngineError ValidateAdjustmentStudy(const AdjustmentStudyConfig& config);

// Refuses a fixed step that would be unstable for the lightest, largest particle in the
// jet's core: explicit methods need h |lambda| inside their stability region, with
// lambda = -1/t_relax and t_relax = m / (rho c_D A u_max) for quadratic drag linearised
// about the slip speed u_max (the jet's exit speed on the axis). Returns kNumerical with
// the safe step in the message.
EngineError CheckStepStability(const AdjustmentStudyConfig& config);
// The largest fixed step CheckStepStability accepts (s); +inf for the adaptive integrator.
double StableTimeStep(const AdjustmentStudyConfig& config);
// The step a scenario gets when it names none: kDefaultMaxTimeStep, or the stable step
// rounded down to 1, 2 or 5 times a power of ten when that is smaller (the seed's envelope
// puts its lightest mass with the largest area, which relaxes to the jet in ~0.2 ms).
inline constexpr double kDefaultMaxTimeStep = 1e-3;  // s
double DefaultTimeStep(const AdjustmentStudyConfig& config);
// `config` with integration.time_step 0 replaced by DefaultTimeStep(config).
AdjustmentStudyConfig WithDefaultTimeStep(AdjustmentStudyConfig config);

EngineError RunAdjustmentStudy(const AdjustmentStudyConfig& config, RunObserver& observer,
                               AdjustmentStudyResult* result);

// The model one velocity of one material is optimised on.
AdjustmentModel MakeAdjustmentModel(const AdjustmentStudyConfig& config, const MaterialSpec& material,
                                    double belt_velocity);
GeometryDelta DeltaOf(const AdjustmentRow& row);
Timing TimingOf(const AdjustmentRow& row);

WorkPrecisionResult RunWorkPrecision(const AdjustmentStudyConfig& config, const std::vector<AdjustmentRow>& rows);

}  // namespace sorter::engine
