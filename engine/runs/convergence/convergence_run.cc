#include "engine/runs/convergence/convergence_run.h"

#include "engine/runs/convergence/collision_convergence.h"
#include "engine/runs/convergence/ejection_convergence.h"
#include "engine/runs/convergence/flight_2d_convergence.h"
#include "engine/runs/convergence/sorting_convergence.h"

namespace sorter::engine::convergence {

const char* SubjectName(Subject s) {
  switch (s) {
    case Subject::kFlight2D: return "flight_2d";
    case Subject::kEjection: return "ejection";
    case Subject::kCollision: return "collision";
    case Subject::kSorting: return "sorting";
  }
  return "";
}

EngineError RunConvergence(const ConvergenceConfig& c, RunObserver& observer, ConvergenceResult* out) {
  switch (c.subject) {
    case Subject::kFlight2D: return RunFlight2DConvergence(c.flight_2d, observer, out);
    case Subject::kEjection: return RunEjectionConvergence(c.ejection, c.timing_repeats, observer, out);
    case Subject::kCollision: return RunCollisionConvergence(c.collision, c.timing_repeats, observer, out);
    case Subject::kSorting: return RunSortingConvergence(c.sorting, observer, out);
  }
  return EngineError::Invalid("convergence.subject: not set");
}

}  // namespace sorter::engine::convergence
