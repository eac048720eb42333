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

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/transport/particle_snapshot.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting {

// InvalidConfig naming the field for bad values (a nozzle bar outside the domain, a
// container that intersects the belt, a frame rate too low to see a particle twice in the
// camera area, ...); kNumerical with time and cause when the run diverges; kCancelled
// when the observer says stop. Progress details carry the partial rates.
EngineError RunSorting(const SortingRunConfig& config, RunObserver& observer, SortingRunResult* out,
                       dem::SnapshotSink* snapshots = nullptr, double snapshot_interval = 0.0);

}  // namespace sorter::engine::sorting
