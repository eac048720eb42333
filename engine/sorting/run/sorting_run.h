// The sorting run (PHYSICS.md §5, §7; seed §6). One DEM world holds the belt, the chute,
// the feed and the particles in free flight after the discharge edge; each step is
//
//   DEM step (insert, integrate, neighbours, contacts, integrate, drag, remove)
//   sense     line crossings (line scan, ICV) or camera frames (tracking)
//   actuate   predictions -> nozzle choice -> valve commands (logged)
//   fates     particles crossing a container opening, or leaving the domain (lost)
//
// Drag acts only on clumps inside an open nozzle's coupling region (no fluid work
// elsewhere), integrated as an exact relaxation toward the air velocity over the step.
// Determinism: the same config, seed and thread count give identical results.
#pragma once

#include <string>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/transport/particle_snapshot.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting {

// InvalidConfig naming the field for bad values (a nozzle bar outside the domain, a
// container that intersects the belt, a frame rate too low to see a particle twice in the
// camera area, ...); kNumerical with time and cause when the run diverges; kCancelled
// when the observer says stop. Progress details carry the partial rates.
//
// Checkpoints (docs/checkpoints.md): after every completed step the run asks
// observer.ShouldCheckpoint() and, on true, hands its whole state to
// observer.OnCheckpoint. A run that writes snapshots takes no checkpoints (the sink's own
// state is not part of it).
EngineError RunSorting(const SortingRunConfig& config, RunObserver& observer, SortingRunResult* out,
                       dem::SnapshotSink* snapshots = nullptr, double snapshot_interval = 0.0);

// Continues a run of `config` from a state OnCheckpoint handed out. The result equals the
// uninterrupted run's bit for bit, except the wall-clock fields (summary.wall_time_seconds,
// sphere_steps_per_second, subsystems.fluid_seconds, error_budget.wall_time_seconds), which
// time the resumed attempt alone. It keeps checkpointing like RunSorting. The run keeps the
// thread counts it was started with (config.threads and config.adjustment.threads are
// taken from the state; bit-identity holds for a fixed count only).
//
// InvalidConfig "state: ..." with *state_refused = true (nothing ran; the caller may start
// from scratch instead) when the bytes are damaged, come from another engine version or
// layout, or belong to another config. Any other error is the run's own, as RunSorting's.
EngineError ResumeSorting(const SortingRunConfig& config, const std::string& state, RunObserver& observer,
                          SortingRunResult* out, bool* state_refused = nullptr);

// Where a state stands, read from its header alone (no config needed).
struct SortingStateInfo {
  std::string engine_version;   // kEngineVersion of the engine that wrote it
  long long step = 0;           // steps completed
  long long step_count = 0;     // steps of the whole run
  double simulated_time = 0.0;  // s
  int threads = 0;              // the run's DEM threads
  int adjustment_threads = 0;   // the optimiser's threads
};
EngineError InspectSortingState(const std::string& state, SortingStateInfo* out);

}  // namespace sorter::engine::sorting
