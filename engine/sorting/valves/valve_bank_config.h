// How the valves of the nozzle bar respond to commands (PHYSICS.md §5 "Valves", seed
// Fig. 5): either the jet exists exactly during each commanded window (instantaneous), or
// the valve needs open_lag to open and close_lag to close, during which the jet strength
// ramps linearly (lagged). The lags are in seconds like every other time in the engine
// (the seed quotes 5 ms).
#pragma once

#include "engine/core/engine_error.h"

namespace sorter::engine::sorting {

enum class ValveMode {
  kInstantaneous,  // full strength exactly inside each window, nothing outside
  kLagged,         // ramps 0->1 over open_lag before and 1->0 over close_lag after a window
};

const char* ValveModeName(ValveMode mode);  // "instantaneous", "lagged"

// What a lagged valve does with a command whose window overlaps (or follows too closely) a
// window already scheduled on the same nozzle. Instantaneous valves always merge.
enum class LaggedOverlap {
  // PHYSICS.md §5 cases c-d: the new window cannot start before prev_end + L_close +
  // L_open; it is narrowed to what is left of it after that, or blocked when nothing is.
  kNarrow,
  // Our option: a window that overlaps or touches a scheduled one extends it (the valve is
  // open anyway, no close/open cycle is needed). Logged as merged.
  kMerge,
};

const char* LaggedOverlapName(LaggedOverlap overlap);  // "narrow", "merge"

struct ValveBankConfig {
  // Nozzles along the bar, >= 1. Default 32 (seed: 32 nozzles of 5 mm).
  int nozzle_count = 32;
  // Default instantaneous: the mode of most of the seed's sorting results (Figs. 13-17).
  ValveMode mode = ValveMode::kInstantaneous;
  // s, L_open, default 0.005. Finite and >= 0. Validated in both modes, used in lagged only.
  double open_lag = 0.005;
  // s, L_close, default 0.005. Finite and >= 0. Validated in both modes, used in lagged only.
  double close_lag = 0.005;
  // Default narrow/block as PHYSICS.md §5 specifies. Validated in both modes, used in
  // lagged only.
  LaggedOverlap lagged_overlap = LaggedOverlap::kNarrow;
};

ValveBankConfig DefaultValveBankConfig();

// InvalidConfig naming the field ("valves.nozzle_count", "valves.open_lag", ...).
EngineError ValidateValveBankConfig(const ValveBankConfig& config);

}  // namespace sorter::engine::sorting
