// One scheduled window of one nozzle and the jet strength it produces over time.
//
//   strength
//     1 |          +-----------+
//       |         /|           |'.
//       |       /  |           |   '.
//     0 |_____/____|___________|______'.____ t
//      start-L_open start      end    end+L_close
//
// [start, end] is the full-strength part. The ramps are linear (PHYSICS.md §5); with both
// lags zero (instantaneous valves) the strength is 1 on [start, end] and 0 elsewhere.
// A zero-length window (start == end) is a valid pulse: in lagged mode a triangle.
#pragma once

namespace sorter::engine::sorting {

struct ValveWindow {
  double start = 0.0;  // s, full strength from here
  double end = 0.0;    // s, to here; end >= start
};

// Strength in [0, 1] at time t of window w with the given ramp lengths (s, >= 0).
inline double WindowStrength(const ValveWindow& w, double open_lag, double close_lag, double t) {
  if (t < w.start) {
    const double before = w.start - t;
    return before < open_lag ? 1.0 - before / open_lag : 0.0;
  }
  if (t <= w.end) return 1.0;
  const double after = t - w.end;
  return after < close_lag ? 1.0 - after / close_lag : 0.0;
}

}  // namespace sorter::engine::sorting
