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
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void OnProgress(const RunProgress& /*progress*/) {}
  // Polled at safe points (every optimiser generation at least); true stops the run,
  // which then returns EngineErrorKind::kCancelled.
  virtual bool ShouldStop() { return false; }
};

// The observer used when nobody listens.
RunObserver& NullObserver();

}  // namespace sorter::engine
