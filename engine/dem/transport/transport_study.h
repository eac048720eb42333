// The transport study (PHYSICS.md §7, seed §4.1, Fig. 8): clumps fed at a mass flow into
// the feed box fall on the chute, slide onto the moving belt and leave it at the discharge
// edge (x = 0). For every belt velocity x mass flow one DEM run answers: how fast the
// particles leave the belt per material (mean, spread, histogram of v_x), how densely they
// cover the belt before the edge (occupancy density), and how both evolve in time.
//
// Each point is its own DemWorld, run for `duration` of simulated time; statistics count
// only after `warmup` (the belt must fill first). Points run one after the other, each on
// `threads` threads, so a point's result depends on the scenario, seed and thread count
// only.
//
// Definitions (our choices where the seed is silent):
//  - edge crossing: a clump's centre of mass passes x = edge_x moving downstream; its
//    velocity at that step is the "velocity when entering the free flight" of Fig. 8 (a).
//  - occupancy density (seed: "fraction of the total belt area that is particle-covered"):
//    the belt window x in [edge_x - occupancy_window_length, edge_x], y across the belt, is
//    rasterised in square cells of occupancy_cell; a cell is covered when its centre lies in
//    the vertical projection of a sphere whose centre is within 2 largest radii of the belt
//    surface. Averaged over samples every sample_interval after warm-up. The default window
//    is the seed's area-scan detection zone (10 cm before the edge, seed §3, Fig. 2 (4a-4b)).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/clump/clump_library_io.h"
#include "engine/dem/transport/dem_settings.h"
#include "engine/dem/transport/particle_snapshot.h"
#include "engine/geometry/aabb.h"
#include "engine/geometry/sorter_scene_geometry.h"

namespace sorter::engine::dem {

struct TransportMaterial {
  std::string name;        // e.g. "brick"; names rows of the result
  std::string pair_code;   // its code in the pair table, e.g. "B" (seed Tab. 1)
  ClumpLibrary library;    // the clump templates fed for this material (any frame; made principal)
  double mass_fraction = 1.0;  // of the feed by mass; fractions of all materials sum to 1
};

struct TransportStudyConfig {
  geometry::SorterSceneGeometryConfig geometry;  // belt_velocity is set per point
  std::vector<double> belt_velocities{0.9, 1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.3, 2.5, 2.7, 2.9};  // m/s
  std::vector<double> mass_flows{0.1, 0.5};  // kg/s (100 and 500 g/s)
  std::vector<TransportMaterial> materials;
  DemSettings dem;
  double gravity = 9.81;  // m/s^2, along -z

  // Feed box (PHYSICS.md §1): 0.10 x 0.06 x 0.23 m above the chute, centred across the
  // belt. New clumps are placed at rest inside it, randomly oriented, apart from all others.
  geometry::Aabb feed_box{Eigen::Vector3d(-0.64, 0.04, 0.17), Eigen::Vector3d(-0.54, 0.10, 0.40)};

  double duration = 5.0;   // s simulated per point
  double warmup = 1.5;     // s; statistics start here, < duration
  double edge_x = 0.0;     // m, the discharge edge
  int histogram_bins = 30;
  double histogram_max_velocity = 4.5;   // m/s; bins cover [0, max), outliers go to the end bins
  double occupancy_window_length = 0.10; // m upstream of the edge
  double occupancy_cell = 0.5e-3;        // m
  double sample_interval = 0.01;         // s, occupancy samples and time-series bins

  uint64_t seed = 1;
  int threads = 1;

  // Particle snapshots every snapshot_interval (s) of the first point only when > 0.
  double snapshot_interval = 0.0;
  SnapshotSink* snapshots = nullptr;  // not owned; required when snapshot_interval > 0
};

// Per point and material: what left the belt after warm-up.
struct TransportEdgeStats {
  double belt_velocity = 0.0;   // m/s
  double mass_flow = 0.0;       // kg/s, set at the inlet (all materials)
  std::string material;
  long long count = 0;          // clumps that crossed the edge after warm-up
  double mass_flow_at_edge = 0.0;   // kg/s of this material, measured
  double mean_velocity = 0.0;   // m/s, mean v_x at the edge
  double velocity_std = 0.0;    // m/s, sample standard deviation of v_x
  double velocity_p05 = 0.0;    // m/s, 5th percentile
  double velocity_p95 = 0.0;    // m/s, 95th percentile
  double mean_lateral_velocity = 0.0;   // m/s, mean |v_y|
  double occupancy = 0.0;       // covered fraction of the window by this material's spheres
  double slip = 0.0;            // 1 - mean_velocity / belt_velocity
};

// Per point: the whole feed.
struct TransportPointSummary {
  double belt_velocity = 0.0;
  double mass_flow = 0.0;
  double occupancy = 0.0;        // covered fraction of the window, all materials, time mean
  double occupancy_std = 0.0;    // spread between samples
  long long inserted = 0;        // clumps fed over the whole run
  long long crossed = 0;         // clumps that crossed the edge (whole run)
  long long lost = 0;            // clumps removed elsewhere (left the domain not over the edge)
  long long inlet_deferred = 0;  // insertions postponed because the feed box was full
  long long peak_clumps = 0;
  long long steps = 0;
  long long sphere_steps = 0;
  double wall_time_seconds = 0.0;
  double sphere_steps_per_second = 0.0;
};

struct TransportHistogramBin {
  double belt_velocity = 0.0, mass_flow = 0.0;
  std::string material;
  double velocity_lo = 0.0, velocity_hi = 0.0;  // m/s
  long long count = 0;
  double fraction = 0.0;  // of the material's crossings at this point
};

// One time bin of sample_interval at one point (whole run, warm-up included, so that the
// approach to steady state is visible).
struct TransportTimeSample {
  double belt_velocity = 0.0, mass_flow = 0.0;
  double time = 0.0;             // s, end of the bin
  std::string material;          // "" = all materials
  long long crossings = 0;       // edge crossings in the bin
  double mean_velocity = 0.0;    // m/s, NaN when none crossed
  double occupancy = 0.0;        // sampled at `time`
  long long clumps_in_scene = 0;
};

struct TransportStudyResult {
  std::vector<TransportEdgeStats> edge;
  std::vector<TransportPointSummary> points;
  std::vector<TransportHistogramBin> histogram;
  std::vector<TransportTimeSample> time_series;
  int threads = 1;
  double wall_time_seconds = 0.0;
};

// InvalidConfig naming the field for bad values (velocities, flows, fractions, box,
// warm-up >= duration, a material pair missing from the table, templates outside the
// sieve range); kNumerical with the safe step for a step too large for the contact time,
// and with time and cause when a run diverges; kCancelled when the observer says stop.
// The study checkpoints whenever observer.ShouldCheckpoint() says so between two steps
// (docs/checkpoints.md), except when it writes snapshots.
EngineError RunTransportStudy(const TransportStudyConfig& config, RunObserver& observer, TransportStudyResult* out);

// Continues a study from a state that RunObserver::OnCheckpoint of an earlier run of the
// same config handed out, with the thread count that run used; the result equals the
// uninterrupted run's except for wall times (a finished point keeps the wall time it
// took; the point in progress counts only this attempt's). A state that is damaged, from
// another engine version or from another config is refused (InvalidConfig "state: ...",
// *state_refused = true) before anything runs. Snapshots are never written on resume.
EngineError ResumeTransportStudy(const TransportStudyConfig& config, const std::string& state, RunObserver& observer,
                                 TransportStudyResult* out, bool* state_refused = nullptr);

// Where a state stands, read from its header alone.
struct TransportStateInfo {
  std::string engine_version;
  long long point = 0, point_count = 0;  // the point in progress, of all points
  long long step = 0, step_count = 0;    // steps of that point done, of a point's steps
  double simulated_time = 0.0;           // s, in that point
  int threads = 0;
};
EngineError InspectTransportState(const std::string& state, TransportStateInfo* out);

}  // namespace sorter::engine::dem
