#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting {

const char* SortingModelName(SortingModelKind m) {
  switch (m) {
    case SortingModelKind::kLineScan: return "line_scan";
    case SortingModelKind::kTracking: return "tracking";
    case SortingModelKind::kIdealConstantVelocity: return "ideal_constant_velocity";
  }
  return "?";
}

}  // namespace sorter::engine::sorting
