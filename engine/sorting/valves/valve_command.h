// The nozzle log (PHYSICS.md §5): one entry per command the controller issued, in issue
// order, with what the valve bank made of it, and the counters the sorting results report
// beside the rates (seed §6: narrowed and blocked activations).
#pragma once

#include <cstdint>
#include <vector>

namespace sorter::engine::sorting {

struct ValveCommand {
  int nozzle = 0;
  uint32_t particle = 0;         // the particle the window was commanded for
  double requested_start = 0.0;  // s, when the controller wants full strength
  double requested_end = 0.0;    // s
  // s: the part of the requested window during which the nozzle is at full strength as
  // scheduled when the command was taken (see ValveBank for the rules). For a merged
  // command this is the request clipped to the merged window it joined, so effective_end -
  // effective_start is the jet time this particle's window gets. Both NaN when blocked.
  double effective_start = 0.0;
  double effective_end = 0.0;
  bool narrowed = false;  // the effective window is shorter than the requested one
  bool blocked = false;   // no full-strength time at all; nothing was scheduled
  bool merged = false;    // joined (extended) a window already scheduled on this nozzle
  double issued_at = 0.0; // s, simulated time the controller sent the command
};

struct ValveCounters {
  long long commands = 0;     // logged commands
  long long activations = 0;  // commands not blocked (merged ones included)
  long long narrowed = 0;     // commands with narrowed set (merged ones included)
  long long blocked = 0;
  long long merged = 0;
  // Separate open-close cycles scheduled: a new window adds one, a merge none, a command
  // that bridges k scheduled windows into one removes k - 1.
  long long openings = 0;
  // s per nozzle: full-strength time of the scheduled windows, merged windows counted once
  // (ramps excluded). Not changed by ValveBank::Forget.
  std::vector<double> open_time;

  double TotalOpenTime() const {
    double sum = 0.0;
    for (double t : open_time) sum += t;
    return sum;
  }
};

}  // namespace sorter::engine::sorting
