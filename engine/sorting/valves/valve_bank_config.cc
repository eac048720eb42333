#include "engine/sorting/valves/valve_bank_config.h"

#include <cmath>

namespace sorter::engine::sorting {

const char* ValveModeName(ValveMode mode) {
  switch (mode) {
    case ValveMode::kInstantaneous: return "instantaneous";
    case ValveMode::kLagged: return "lagged";
  }
  return "unknown";
}

const char* LaggedOverlapName(LaggedOverlap overlap) {
  switch (overlap) {
    case LaggedOverlap::kNarrow: return "narrow";
    case LaggedOverlap::kMerge: return "merge";
  }
  return "unknown";
}

ValveBankConfig DefaultValveBankConfig() { return ValveBankConfig{}; }

EngineError ValidateValveBankConfig(const ValveBankConfig& config) {
  if (config.nozzle_count < 1) return EngineError::Invalid("valves.nozzle_count: must be >= 1");
  if (config.mode != ValveMode::kInstantaneous && config.mode != ValveMode::kLagged)
    return EngineError::Invalid("valves.mode: unknown value");
  if (config.lagged_overlap != LaggedOverlap::kNarrow && config.lagged_overlap != LaggedOverlap::kMerge)
    return EngineError::Invalid("valves.lagged_overlap: unknown value; allowed: narrow, merge");
  if (!std::isfinite(config.open_lag) || config.open_lag < 0.0)
    return EngineError::Invalid("valves.open_lag: must be finite and >= 0");
  if (!std::isfinite(config.close_lag) || config.close_lag < 0.0)
    return EngineError::Invalid("valves.close_lag: must be finite and >= 0");
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
