// Expansion of a sweep (Scenario.sweep, PHYSICS.md §7) into its grid points, each one a
// sorting run (Scenario.sorting_run) that becomes a child job.
//
// Grid: the Cartesian product belt_velocities × mass_flows × mixtures × models ×
// valve_modes. An empty axis is a single value, the base's: the child keeps the base's
// field as it is (absent fields take their documented defaults), and the point reports
// the value that applies (belt velocity 1.1 m/s, mass flow 0.1 kg/s, the base's feed as
// mixture "", the scenario's sorting model and valve mode).
//
// Order (point index i, also the child's point_index and the row order of the result):
// row-major in the order of the axes above, belt_velocities varying slowest and
// valve_modes fastest, each axis in the order of its list:
//     i = (((v · M + m) · X + x) · D + d) · L + l
// with v, m, x, d, l the positions on the axes and M, X, D, L the sizes of the later axes
// (an empty axis counts 1). Repeated values are kept: they are replicates, each with its
// own seed.
//
// Seeds: point i runs with the (i+1)-th output of SplitMix64 started at the scenario's
// seed s (default 1): seed_i = mix(s + (i+1) · 0x9E3779B97F4A7C15), where mix is
// SplitMix64's output function. Points thus get well-mixed, distinct seeds (SplitMix64 is
// a bijection of its counter), and the same sweep always gives the same seeds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// Defaults of SortingRun (sorting.proto) as the points report them when an axis is empty
// and the base leaves the field unset: the engine's SortingRunConfig defaults, read in the
// .cc so that this header (included across the server) pulls in no engine header.
double DefaultSortingBeltVelocity();  // m/s
double DefaultSortingMassFlow();      // kg/s
uint64_t DefaultScenarioSeed();

struct SweepPoint {
  int index = 0;                 // position in the grid (order above)
  double belt_velocity = 0.0;    // m/s, the value that applies
  double mass_flow = 0.0;        // kg/s, the value that applies
  std::string mixture;           // the mixture's label; "" = the base's feed
  int mixture_index = -1;        // into SweepRun.mixtures; -1 = the base's feed
  v1::SortingModel model = v1::SORTING_MODEL_UNSPECIFIED;  // as the child's scenario holds it
  v1::ValveMode valve_mode = v1::VALVE_MODE_UNSPECIFIED;   // as the child's scenario holds it
  uint64_t seed = 0;             // the child's Scenario.seed
};

// Axis sizes, an empty axis counting 1. Each axis is at most 2^31 long (a repeated field),
// so the product of five fits in 64 bits only when validation has bounded them first
// (sweep_validation.h: at most 1000 each); the product saturates at UINT64_MAX.
struct SweepAxes {
  uint64_t belt_velocities = 1, mass_flows = 1, mixtures = 1, models = 1, valve_modes = 1;
  uint64_t Points() const;
  // "belt_velocities 11 × mass_flows 2 × mixtures 2 × models 3 × valve_modes 2".
  std::string ToString() const;
};
SweepAxes AxesOf(const v1::SweepRun& sweep);

// SplitMix64 seed of point `index` (see the top of this file).
uint64_t SweepChildSeed(uint64_t scenario_seed, uint64_t index);

// Every point of the sweep of `scenario` (which must hold a sweep) in grid order.
// REQUIRES: AxesOf(scenario.sweep()).Points() is small enough to hold in memory (callers
// check it against the sweep limit first).
std::vector<SweepPoint> ExpandSweepPoints(const v1::Scenario& scenario);

// The sorting-run scenario of one point: the sweep's scenario with `run` = the base with
// the point's belt velocity, mass flow and mixture feed applied, Scenario.sorting with the
// point's model and valve mode, and the point's seed.
v1::Scenario SweepChildScenario(const v1::Scenario& scenario, const SweepPoint& point);

// Row names of enum values: "line_scan", "tracking", "ideal_constant_velocity";
// "instantaneous", "lagged". Unset values are named by the engine's defaults ("tracking",
// "instantaneous"), which is what a run without them uses.
std::string SortingModelRowName(v1::SortingModel model);
std::string ValveModeRowName(v1::ValveMode mode);

// "v=1.3 m/s, 0.5 kg/s, 20:80, tracking, lagged": the point's values in grid order; the
// mixture is left out when the axis is empty.
std::string DescribeSweepPoint(const SweepPoint& point);

}  // namespace sorter::scenario
