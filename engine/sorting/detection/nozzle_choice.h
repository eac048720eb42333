// Which nozzles of the bar to fire for a predicted particle (PHYSICS.md §5): all nozzles
// whose span overlaps the predicted y-interval [y_A - w/2, y_A + w/2] (w: the measured
// y-extent), 1 to 3 of them.
//
// Nozzle i spans [y_first + i pitch, y_first + (i + 1) pitch). Rules, our choices where the
// text is silent:
// - "overlaps" means a common interior: an interval that only touches a nozzle's edge does
//   not choose it;
// - the interval is clamped to the bar: nozzles exist only from 0 to count - 1, and an
//   interval that misses the bar (or only touches its end) chooses none;
// - when y_A lies on the bar, the nozzle containing y_A is always chosen, so a point-like
//   particle (w = 0) still gets one (y_A exactly on the bar's upper end: the last nozzle);
// - more than max_nozzles overlapping: the max_nozzles whose centres are nearest to y_A
//   (exact ties go to the lower index), i.e. the core of a wide particle is blown.
#pragma once

#include <vector>

#include "engine/core/engine_error.h"

namespace sorter::engine::sorting {

struct NozzleBarLayout {
  int count = 32;          // nozzles, >= 1
  double pitch = 5e-3;     // m, > 0: the width each nozzle owns
  double y_first = -0.01;  // m, y of nozzle 0's lower edge: a 0.16 m bar centred on the
                           // 0.14 m belt (PHYSICS.md §1)
};

// Names the first field out of range ("sorting.nozzles.<field>: ...").
EngineError ValidateNozzleBarLayout(const NozzleBarLayout& layout);

double NozzleCentre(const NozzleBarLayout& layout, int nozzle);

// Nozzle indices in ascending order. REQUIRES: y_extent >= 0, max_nozzles >= 1.
std::vector<int> ChooseNozzles(const NozzleBarLayout& layout, double y_centre, double y_extent, int max_nozzles = 3);

}  // namespace sorter::engine::sorting
