// RunObserver: how a running simulation talks to whoever started it, without knowing
// who that is (worker, CLI, test). Called from the engine's own thread; implementations
// must be cheap and must not throw.
#pragma once

#include <string>

namespace sorter::engine {

struct RunProgress {
  double fraction = 0.0;        // 0..1 of the whole run
  std::string detail;           // e.g. "brick v=1.30 m/s O.2 gen 12"
  long long step_index = 0;     // completed units of work (optimiser stages, ...)
  long long step_count = 0;     // all units of work
  double elapsed_seconds = 0.0; // wall time since the run started
  long long sphere_steps = 0;  // sphere-steps done so far
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void OnProgress(const RunProgress& /*progress*/) {}
  // Polled at safe points (every optimiser generation at least); true stops the run,
  // which then returns EngineErrorKind::kCancelled.
  virtual bool ShouldStop() { return false; }

  // Checkpoints (docs/checkpoints.md). Polled at safe points between steps (the sorting
  // run: once after every completed step, so an observer may count the calls); true makes
  // the run call OnCheckpoint with its whole state, which the run's resume entry point
  // (ResumeSorting) continues from bit-identically. Taking a checkpoint only reads the
  // state: a run's results do not depend on when, or how often, it checkpoints.
  virtual bool ShouldCheckpoint() { return false; }
  // state_bytes: opaque (engine/core/state_stream.h); simulated_time: s, the run's time at
  // the checkpoint. Called on the engine's thread, which waits for it: hand the bytes to
  // another thread for anything slow (the worker uploads them in the background).
  virtual void OnCheckpoint(const std::string& /*state_bytes*/, double /*simulated_time*/) {}
};

// The observer used when nobody listens.
RunObserver& NullObserver();

}  // namespace sorter::engine
