// The valves of the nozzle bar (PHYSICS.md §5 "Valves", seed Fig. 5 cases a-d): commands
// from the controller become per-nozzle full-strength windows, and the DEM step asks for
// each nozzle's opening fraction s(t) in [0, 1] that scales its jet (§4).
//
// Terms, for a command with requested window [s, e] issued at t_i on one nozzle:
//   lead = open_lag in lagged mode, 0 in instantaneous mode
//   gap  = close_lag + open_lag in lagged mode, 0 in instantaneous mode
// The controller knows the lag and sends the open signal `lead` before s, so an
// unobstructed window is at full strength exactly on [s, e] (case b); the strength ramps
// up over [s - open_lag, s] and down over [e, e + close_lag] (valve_window.h).
//
// Rules (first come, first served: a scheduled window is never shortened or moved later;
// a command only adds to the schedule):
//  1. Causality. The bank never changes the strength at times before t_i: a window that
//     opens, or whose start is moved earlier, reaches full strength no earlier than
//     t_i + lead; a window can be extended past its end only while it has not started to
//     close (end >= t_i). A window with end < t_i is "closed". This only narrows a
//     command that asks for a time the valve can no longer reach; the seed's controller
//     always commands ahead of time.
//  2. Merge, only in instantaneous mode and in lagged mode with lagged_overlap = kMerge
//     (our option; the seed defines only cases a-d and PHYSICS.md §5 merges only
//     instantaneous windows). The not-closed windows that overlap or touch the request
//     (start <= e and s <= end) are fused with it into one window, extended down to s and
//     up to e as far as the gap to the neighbouring windows and rule 1 allow: the valve is
//     already open, no close/open cycle is needed. It can bridge several windows. The
//     command is logged merged; its effective window is the request clipped to the fused
//     window (the jet time this particle's window gets), so it is narrowed only if a
//     neighbour's gap or rule 1 cut the extension short. A merge is never blocked.
//  3. Otherwise a new window
//         [max(s, prev_end + gap, t_i + lead), min(e, next_start - gap)]
//     narrowed (case c) when shorter than requested, blocked (case d) when empty (start >
//     end; a zero-length window is a valid, narrowed pulse). With merging, prev/next are
//     the nearest scheduled windows before/after the request (closed ones included). In
//     lagged mode with kNarrow (the default, PHYSICS.md §5) nothing merges: prev is the
//     last window that starts at or before max(s, t_i + lead), overlapping the request or
//     not, and next the first one after it, so a request inside or right after a scheduled
//     window keeps only what lies after prev_end + gap (usually nothing: blocked).
//     Commands may arrive out of start order (a fast particle detected later can be due
//     earlier), hence the check against the window after the request too: its start
//     minus the gap cuts the new window's end.
// In instantaneous mode the gap is 0 and touching windows merge, so only rule 1 narrows.
// Consecutive windows of one nozzle are always at least `gap` apart, so their ramps never
// overlap and at most one window decides the strength at any time.
//
// Why narrow/block is the lagged default: it is the seed's Fig. 5 and PHYSICS.md §5 as
// written, and it is what the seed's narrowed/blocked statistics count. Merging keeps the
// valve open for the second particle (more jet time, fewer blocked commands: for requests
// of length Δt at random times, the blocked share of a pair falls from G to G - Δt of the
// pair's separations, G = gap; tests/engine/sorting/valves/valve_bank_poisson_test.cc).
//
// Lookups: per nozzle a vector of windows sorted by time, retained from a head index.
// Forget(t) advances the heads past windows whose ramp ended before t (compacting now and
// then), so the retained part holds only the few windows scheduled ahead and a query is a
// binary search over a handful: O(1) amortised when Forget is called every step. The
// const queries touch no mutable state and may run concurrently.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/state_stream.h"
#include "engine/sorting/valves/valve_bank_config.h"
#include "engine/sorting/valves/valve_command.h"
#include "engine/sorting/valves/valve_window.h"

namespace sorter::engine::sorting {

class ValveBank {
 public:
  ValveBank() = default;  // no nozzles; use Build

  // InvalidConfig naming the field (ValidateValveBankConfig).
  static EngineError Build(const ValveBankConfig& config, ValveBank* out);

  // Schedules and logs one command. InvalidConfig naming the field, and nothing logged,
  // for: nozzle outside [0, nozzle_count), a non-finite time, end < start, or issued_at
  // earlier than the previous command's (commands come in issue order).
  EngineError Command(int nozzle, uint32_t particle, double start, double end, double issued_at);

  // REQUIRES: 0 <= nozzle < nozzle_count(); t not earlier than the last Forget horizon.
  double OpeningFraction(int nozzle, double t) const;
  // Whether any nozzle has a strength > 0 at t (so the jets need evaluating at all).
  bool AnyOpen(double t) const;
  // out resized to nozzle_count(); (*out)[n] = OpeningFraction(n, t).
  void Fractions(double t, std::vector<double>* out) const;

  // Drops the windows whose strength is zero from t on (ramp included), keeping every
  // answer for times >= t unchanged. The end of the last dropped window still counts as
  // the "prev" of rule 3, so later commands keep their gap to it; dropped windows can no
  // longer be merged into (they are closed for any command issued at or after t).
  void Forget(double t);

  const std::vector<ValveCommand>& log() const { return log_; }
  const ValveCounters& counters() const { return counters_; }
  const ValveBankConfig& config() const { return config_; }
  int nozzle_count() const { return static_cast<int>(nozzles_.size()); }
  // The retained windows of a nozzle, sorted by time (for output and tests).
  std::span<const ValveWindow> Windows(int nozzle) const;

  // Checkpoints (docs/checkpoints.md): the schedule (dropped windows included, so that the
  // restored bank compacts exactly as the original), the log and the counters. LoadState
  // into a bank built from the same config; InvalidConfig "state: ..." otherwise.
  void SaveState(StateWriter* out) const;
  EngineError LoadState(StateReader* in);

 private:
  struct Nozzle {
    std::vector<ValveWindow> windows;  // sorted; [head, size) retained
    size_t head = 0;
    double forgotten_end = 0.0;        // end of the last dropped window
    bool forgot_any = false;
  };

  void Schedule(Nozzle& nozzle, ValveCommand* c);

  ValveBankConfig config_;
  double lead_ = 0.0;        // s, open ramp used for scheduling and strength
  double close_ramp_ = 0.0;  // s
  double gap_ = 0.0;         // s
  bool merge_ = true;        // rule 2 applies (instantaneous, or lagged with kMerge)
  std::vector<Nozzle> nozzles_;
  std::vector<ValveCommand> log_;
  ValveCounters counters_;
  double last_issued_at_ = 0.0;
  bool any_command_ = false;
};

}  // namespace sorter::engine::sorting
