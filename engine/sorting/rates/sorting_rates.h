// The rates of a sorting run (PHYSICS.md §5 "Fates", seed §6): per class, the share of the
// particles with a fate that ended in the right container, in the wrong one, and lost,
// which sum to 1 (in-flight particles are excluded from every denominator):
//   TNR = reject particles in the reject container / reject particles with a fate
//   TPR = accept particles in the accept container / accept particles with a fate
// Each share comes with its Wilson 95 % interval (wilson_interval.h). Beside them, by mass:
//   recovery = class mass in its own container / class mass with a fate
//   purity   = mass of the container's own class / all mass in that container
// The mass ratios get no binomial interval (our choice): a mass share is not a count of
// independent trials, and the count-based shares already carry the sampling error.
//
// Empty denominators (no particle of a class with a fate, an empty container) give NaN
// rates and NaN interval bounds, never a division by zero.
#pragma once

#include "engine/sorting/rates/fate_counter.h"
#include "engine/sorting/rates/wilson_interval.h"

namespace sorter::engine::sorting {

// count of total, as a rate with its interval.
struct RateEstimate {
  long long count = 0;
  long long total = 0;
  double rate = 0.0;            // count / total; NaN when total == 0
  ProportionInterval ci95;      // Wilson, z = kWilsonZ95; NaN bounds when total == 0
};

struct ClassRates {
  long long with_fate = 0;  // accept container + reject container + lost
  long long in_flight = 0;
  RateEstimate right_container;  // TNR for reject particles, TPR for accept particles
  RateEstimate wrong_container;
  RateEstimate lost;
  double mass_with_fate = 0.0;    // kg
  double mass_in_flight = 0.0;    // kg
  double mass_recovery = 0.0;     // own-container mass / mass with fate; NaN when no mass
};

struct ContainerContent {
  long long count = 0;           // particles of both classes
  long long own_class_count = 0;
  double mass = 0.0;             // kg, both classes
  double own_class_mass = 0.0;   // kg
  double purity = 0.0;           // own_class_mass / mass; NaN when the container is empty
};

struct SortingRates {
  ClassRates reject;  // right_container is the TNR
  ClassRates accept;  // right_container is the TPR
  ContainerContent reject_container;
  ContainerContent accept_container;

  double tnr() const { return reject.right_container.rate; }
  double tpr() const { return accept.right_container.rate; }
};

SortingRates ComputeSortingRates(const FateTally& tally);

// Both rates of the run known well enough to stop: every class with at least one fate has
// at least min_fates of them and a TNR/TPR Wilson interval no wider than target_width,
// and at least one class has a fate. (A class with no fate yet does not hold the stop
// back; a caller whose feed holds both classes should ask only once both have arrived.)
bool RatesWithinTarget(const SortingRates& rates, double target_width, long long min_fates);

}  // namespace sorter::engine::sorting
