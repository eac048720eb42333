#include "engine/sorting/detection/nozzle_choice.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sorter::engine::sorting {

EngineError ValidateNozzleBarLayout(const NozzleBarLayout& layout) {
  if (layout.count < 1) return EngineError::Invalid("sorting.nozzles.count: must be >= 1");
  if (!(layout.pitch > 0.0)) return EngineError::Invalid("sorting.nozzles.pitch: must be > 0");
  if (!std::isfinite(layout.y_first)) return EngineError::Invalid("sorting.nozzles.y_first: must be finite");
  return EngineError::Ok();
}

double NozzleCentre(const NozzleBarLayout& layout, int nozzle) {
  return layout.y_first + (static_cast<double>(nozzle) + 0.5) * layout.pitch;
}

std::vector<int> ChooseNozzles(const NozzleBarLayout& layout, double y_centre, double y_extent, int max_nozzles) {
  assert(y_extent >= 0.0 && max_nozzles >= 1);
  const double lo = y_centre - 0.5 * y_extent;
  const double hi = y_centre + 0.5 * y_extent;
  std::vector<int> chosen;
  for (int i = 0; i < layout.count; ++i) {
    const double span_lo = layout.y_first + static_cast<double>(i) * layout.pitch;
    const double span_hi = layout.y_first + static_cast<double>(i + 1) * layout.pitch;
    if (lo < span_hi && hi > span_lo) chosen.push_back(i);
  }
  const double bar_hi = layout.y_first + static_cast<double>(layout.count) * layout.pitch;
  if (chosen.empty() && y_centre >= layout.y_first && y_centre <= bar_hi) {
    const int containing = static_cast<int>(std::floor((y_centre - layout.y_first) / layout.pitch));
    chosen.push_back(std::clamp(containing, 0, layout.count - 1));
  }
  if (static_cast<int>(chosen.size()) > max_nozzles) {
    std::stable_sort(chosen.begin(), chosen.end(), [&](int a, int b) {
      return std::abs(NozzleCentre(layout, a) - y_centre) < std::abs(NozzleCentre(layout, b) - y_centre);
    });
    chosen.resize(max_nozzles);
    std::sort(chosen.begin(), chosen.end());
  }
  return chosen;
}

}  // namespace sorter::engine::sorting
