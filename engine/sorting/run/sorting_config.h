// What a sorting run (PHYSICS.md §5, §7; seed §6) is told and what it answers. Plain
// structs, so that the worker maps the service's scenario onto them in one place and the
// run itself (sorting_run.h) stays free of parsing.
//
// The run: the transport set-up (feed inlet, chute, belt; engine/dem/transport) plus what
// happens after the discharge edge: detection (a line or an area-scan camera before the
// edge), prediction to the activation position x_A, nozzle choice, valves, the nozzle
// bar's air field with drag on the particles in free flight, and the containers that
// decide each particle's fate.
//
// Arrangement (nozzle bar, containers, x_A, Δt): either given explicitly, or optimised by
// the 2D adjustment model (engine/adjust) at the particle velocity the run measures at the
// belt edge during its warm-up (the adaptive sorter: the machine measures its own particle
// velocity and adjusts to it). Fates count only after the warm-up, when the arrangement is
// final.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/adjust/adjustment_study.h"
#include "engine/adjust/adjustment_table.h"
#include "engine/dem/clump/clump_library_io.h"
#include "engine/dem/transport/dem_settings.h"
#include "engine/fluid/single_nozzle_field.h"
#include "engine/geometry/aabb.h"
#include "engine/geometry/sorter_scene_geometry.h"
#include "engine/sorting/run/container_model.h"
#include "engine/sorting/valves/valve_bank_config.h"

namespace sorter::engine::sorting {

enum class SortingModelKind { kLineScan, kTracking, kIdealConstantVelocity };
enum class DragAreaKind { kProjection, kEquivalentSphere };
const char* SortingModelName(SortingModelKind m);

struct SortingMaterial {
  std::string name;          // names rows, e.g. "sand_lime_brick"
  std::string pair_code;     // code in the pair table, e.g. "SB"
  ClumpLibrary library;   // templates fed for this material
  double mass_fraction = 1.0;  // of the feed by mass; all sum to 1
  bool reject = false;       // class: reject material is to be ejected
};

// A particle placed explicitly (single-particle tests, user scenes): material index and
// template index into that material's library.
struct SortingParticle {
  int material = 0;
  int template_index = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
};

// The arrangement in the x-z plane (angle conventions: engine/adjust/sorter_geometry_2d.h).
struct SortingArrangement {
  NozzlePlacement nozzle;               // outlet centre x, z; beta
  RejectContainerPlacement reject;      // pivot x, z; alpha; l_c; depth
  AcceptContainerPlacement accept;      // opening height, width, depth
  double accept_x = 0.0;                // m, centre of the accept opening
  double activation_x = 0.0;            // m, x_A: where a predicted particle starts the window
  double activation_duration = 0.0;     // s, Δt
};

enum class ArrangementSource { kExplicit, kOptimiseAtMeasuredVelocity };

struct DetectionSettings {
  double detect_x = -0.005;          // m, x_d: detection line (line scan, ICV) and downstream end of the camera area
  double camera_length = 0.10;       // m, tracking camera area upstream of x_d (seed §3: last 10 cm of belt)
  double frame_rate = 200.0;         // Hz, tracking frames (KIT-ISAS TrackSort default)
  // m/s, v̄ of the line-scan model; 0 = the mean edge velocity of all particles measured
  // during the warm-up.
  double mean_particle_velocity = 0.0;
  double position_noise = 0.0;       // m, std of the measured centroid (0 = perfect, seed)
  double misclassification = 0.0;    // probability a particle is seen as the other class
  // m, the tracker's assumed measurement noise (raised to position_noise when that is
  // larger). Default: the floor kMeasurementSigmaFloor, one camera pixel, so that with
  // perfect detection the filter trusts the centroids it is given; 0.5 mm (the default
  // before issue 18) made it average over the particles' acceleration on the belt.
  double tracking_measurement_sigma = 1e-4;
  int max_nozzles = 3;               // nozzles per particle, 1..3
};

struct ValveSettings {
  ValveMode mode = ValveMode::kInstantaneous;
  double open_lag = 5e-3;            // s, L_open (lagged)
  double close_lag = 5e-3;           // s, L_close (lagged)
  // Lagged only: a window too close to the previous one is narrowed or blocked (PHYSICS.md
  // §5, default) or merged into it (option); valve_bank.h.
  LaggedOverlap lagged_overlap = LaggedOverlap::kNarrow;
  // The nozzles under the feed stay open for the whole run (seed §6.1 "permanently open
  // nozzle"): no detection, no commands.
  bool permanently_open = false;
};

struct SortingRunConfig {
  geometry::SorterSceneGeometryConfig geometry;  // belt velocity here
  std::vector<SortingMaterial> materials;        // >= 1; classes say which is ejected
  double mass_flow = 0.1;                        // kg/s, all materials; 0 = no feed (explicit particles only)
  std::vector<SortingParticle> particles;        // placed at t = 0
  dem::DemSettings dem;
  double gravity = 9.81;
  geometry::Aabb feed_box{Eigen::Vector3d(-0.64, 0.04, 0.17), Eigen::Vector3d(-0.54, 0.10, 0.40)};

  TwinJetConfig jet;                 // the single nozzle's analytic field (and the 2D model's jet)
  // A gridded single-nozzle field (imported CFD) instead of the analytic one in 3D; null =
  // analytic. The 2D adjustment model flies its y = 0 slice, so that the arrangement is
  // optimised for the jet that fires (twin_jet.h JetSlice2D).
  std::shared_ptr<const fluid::SingleNozzleField> field;
  int nozzle_count = 32;
  double nozzle_pitch = 5e-3;        // m
  double air_density = 1.2;          // kg/m^3
  double air_viscosity = 1.8e-5;     // Pa s
  DragAreaKind drag_area = DragAreaKind::kProjection;  // seed: A_perp

  ArrangementSource arrangement_source = ArrangementSource::kExplicit;
  SortingArrangement arrangement;    // explicit, or the initial one the optimiser moves
  // Capture planes at the openings (default) or boxes of DEM walls (container_capture.h;
  // walled needs arrangement_source kExplicit).
  ContainerModel containers = ContainerModel::kCapturePlanes;
  AdjustmentStudyConfig adjustment;  // optimiser settings (materials/velocities are filled by the run)
  // How the optimiser's representative particles are made from the reject material's clump
  // library (PHYSICS.md §6): the envelope (default, the seed's) takes 6 masses over the
  // templates' mass range, each with the smallest and the largest drag area of any template;
  // physical takes each template's mass with its own smallest and largest drag area.
  RepresentativePairing representative_pairing = RepresentativePairing::kEnvelope;

  SortingModelKind model = SortingModelKind::kTracking;
  DetectionSettings detection;
  ValveSettings valves;

  double duration = 5.0;             // s simulated
  double warmup = 1.0;               // s; fates count after it
  double rate_sample_interval = 0.05;  // s, running estimates of the rates
  // Stop early when every present class's 95 % interval is at most this wide; 0 = never.
  double target_interval_width = 0.0;
  uint64_t seed = 1;
  int threads = 1;
  // Build the jets only when first needed (the default). false builds them at the start,
  // as a scene without pruning would: for the pruning benchmark and its test, which must
  // show that results do not depend on it.
  bool prune_unused_subsystems = true;
  // Particles flown again alone at dt and dt/2 for the error budget (flight_recheck.h),
  // drawn from those that left the belt after the warm-up; 0 = no recheck.
  int recheck_sample = 32;
  // s, particle snapshots (RunSorting's sink; the worker writes them); 0 = none.
  double snapshot_interval = 0.0;
  // Evaluate line scan, tracking and ICV on the same particles whichever model fires
  // (shadow_predictions.h): builds the tracker and the line crossings for all three.
  bool shadow_predictions = true;
};

// One commanded nozzle window (the nozzle log).
struct NozzleLogRow {
  int nozzle = 0;
  uint32_t particle = 0;
  double issued_at = 0.0;            // s
  double requested_start = 0.0, requested_end = 0.0;  // s
  double effective_start = 0.0, effective_end = 0.0;  // s, full strength
  bool narrowed = false, blocked = false, merged = false;
};

struct ParticleFateRow {
  uint32_t particle = 0;
  std::string material;
  bool reject = false;               // true class
  bool detected = false;             // seen by the detection
  bool classified_reject = false;    // what the detection said
  int commands = 0;                  // nozzle commands issued for it
  std::string fate;                  // accept_container, reject_container, lost, in_flight
  double time = 0.0;                 // s, when the fate was decided (end of run for in_flight)
  double mass = 0.0;                 // kg
  double edge_velocity = 0.0;        // m/s, v_x when it left the belt (NaN if it did not)
};

// One prediction of one model for one detected particle (shadow_predictions.h), after the
// warm-up: where and when the model said the particle reaches x_A, and where and when its
// centroid really crossed x = x_A.
struct PredictionRow {
  uint32_t particle = 0;
  std::string material;
  std::string model;                 // SortingModelName
  bool fired = false;                // the run's model (its predictions command the valves)
  uint64_t track_id = 0;             // tracking: the track; else 0
  double detect_time = 0.0;          // s, when the prediction was made
  double predicted_time = 0.0;       // s, t_A
  double predicted_y = 0.0;          // m, y_A
  double true_time = 0.0;            // s, centroid crossing x_A; NaN = never (in the run)
  double true_y = 0.0;               // m, at that crossing; NaN = never
  double time_error = 0.0;           // s, predicted - true; NaN without truth
  double y_error = 0.0;              // m, predicted - true; NaN without truth
};

// Per model: the prediction errors over its rows with a truth, and (tracking row only,
// 0 elsewhere) the tracker's diagnostics over the tracks that ended after the warm-up and
// the particles the camera saw after it.
struct PredictionSummaryRow {
  std::string model;
  long long predictions = 0;         // rows
  long long with_truth = 0;          // rows whose particle crossed x_A
  long long particles = 0;           // distinct particles predicted
  double mean_abs_time_error_ms = 0.0, rms_time_error_ms = 0.0, p95_abs_time_error_ms = 0.0;
  double mean_abs_y_error_mm = 0.0, rms_y_error_mm = 0.0, p95_abs_y_error_mm = 0.0;
  double y_error_over_half_pitch_share = 0.0;  // |y error| > nozzle_pitch / 2
  long long camera_particles = 0;    // particles seen in camera frames
  long long tracks_started = 0;
  double tracks_per_particle_mean = 0.0;  // over camera_particles
  long long tracks_per_particle_max = 0;
  long long fragmented_particles = 0;  // in more than one track
  long long gate_misses = 0;         // TrackerCounters::gate_misses
  long long association_errors = 0;  // tracks holding measurements of more than one particle
  long long never_tracked = 0;       // camera particles that crossed x_A without a tracking prediction
};

struct RateRow {
  std::string particle_class;        // "reject" or "accept"
  long long with_fate = 0;           // particles with a fate (in flight excluded)
  long long correct = 0, wrong = 0, lost = 0, in_flight = 0;
  double rate = 0.0;                 // TNR for reject, TPR for accept; NaN without fates
  double rate_lo = 0.0, rate_hi = 0.0;  // Wilson 95 %
  double wrong_share = 0.0, lost_share = 0.0;
  double mass_recovery = 0.0;        // mass in the right container / mass with a fate
  double purity = 0.0;               // of this class's container: its mass of this class / all its mass
};

struct RateSampleRow {
  double time = 0.0;                 // s
  long long reject_with_fate = 0, accept_with_fate = 0;
  double tnr = 0.0, tnr_lo = 0.0, tnr_hi = 0.0;
  double tpr = 0.0, tpr_lo = 0.0, tpr_hi = 0.0;
  long long activations = 0;
};

// Which parts of the scene the run built (PHYSICS.md §7: a scene gets only the subsystems
// it uses). The jets are built at the first valve command, so a run that never fires has
// no air field, no nozzle bar and no forcing stage.
struct SortingSubsystems {
  bool feed_inlet = false;          // mass_flow > 0
  bool tracker = false;             // the tracking model's multi-target tracker
  bool jets = false;                // air field, nozzle bar and drag forcing
  double jets_built_at = 0.0;       // s, when they were built (0 = from the start); NaN = never
  double fluid_seconds = 0.0;       // wall time in the drag forcing stage
  long long coupled_clump_steps = 0;  // clump-steps that felt air
};

// Where a run's wall time went (the step profile): the DEM world's stages, the sorter's
// own stages inside the world's control stage (control.sense, control.actuate,
// control.fates), the arrangement optimisation and the rest (rate samples, progress,
// checkpoints, snapshots; the flight recheck runs after the wall time is taken and has its
// own, SortingErrorBudget::wall_time_seconds).
struct StageTimeRow {
  std::string stage;
  double seconds = 0.0;
  double share = 0.0;          // of the run's wall time
  double per_step_us = 0.0;    // microseconds per step (NaN for optimise and other)
};

struct SortingSummary {
  double belt_velocity = 0.0, mass_flow = 0.0;
  std::string model, valve_mode;
  double measured_particle_velocity = 0.0;  // m/s, mean edge v_x during the warm-up
  double line_scan_velocity = 0.0;          // m/s, v̄ used by the line scan
  SortingArrangement arrangement;           // as used
  bool arrangement_optimised = false;
  long long inserted = 0;
  long long activations = 0, narrowed = 0, blocked = 0, merged = 0;  // after the warm-up
  double narrowed_share = 0.0;              // narrowed / commands
  long long tracks_started = 0, tracks_dropped = 0;
  double simulated_time = 0.0;              // s (less than duration when the target stopped it)
  bool stopped_at_target = false;
  long long steps = 0, sphere_steps = 0;
  double wall_time_seconds = 0.0, sphere_steps_per_second = 0.0;
  // Of this attempt, like the wall time (a resumed run: since the resume).
  long long peak_clumps = 0, peak_spheres = 0;  // the most in the scene at any step's end
  long long neighbour_rebuilds = 0;             // Verlet list builds
  std::string dem_kernel;                       // the DEM step's kernel (StepKernelName)
  SortingSubsystems subsystems;
};

// The run's error budget beside its rates (whose 95 % intervals are in RateRow): the
// discretisation part from a half-step rerun of a sample of particles (flight_recheck.h)
// and what it cost.
struct SortingErrorBudget {
  int sampled = 0;                    // particles flown again; 0 = off, or none left the belt
  int fate_changes = 0;               // fate alone at dt != fate alone at dt/2
  double fate_change_share = 0.0;     // fate_changes / sampled; NaN when nothing was sampled
  double fate_change_lo = 0.0, fate_change_hi = 0.0;  // Wilson 95 %
  double mean_crossing_shift = 0.0;   // m, |opening crossing at dt - at dt/2|, same fate; NaN = none
  double max_crossing_shift = 0.0;    // m
  int interaction_changes = 0;        // fate alone at dt != the full run's (collisions in flight)
  double wall_time_seconds = 0.0;     // the recheck's own cost
};

struct SortingRunResult {
  SortingSummary summary;
  std::vector<RateRow> rates;             // reject, accept (classes present)
  std::vector<RateSampleRow> rate_series;
  std::vector<NozzleLogRow> nozzle_log;
  std::vector<ParticleFateRow> fates;
  std::vector<PredictionRow> predictions;            // empty unless shadow_predictions
  std::vector<PredictionSummaryRow> prediction_summary;  // line scan, tracking, ICV
  std::vector<StageTimeRow> step_profile;  // this attempt's wall time by stage
  AdjustmentRow adjustment_row;           // the optimiser's row when optimised
  SortingErrorBudget error_budget;
  int threads = 1;
  // Conditions the run completed under but a user should know of (feed_occupancy.h: a
  // feed above optical sorting's operating limit).
  std::vector<std::string> warnings;
};

}  // namespace sorter::engine::sorting
