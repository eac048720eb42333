// sorter.v1.Scenario (run kind `sorting`, Scenario.sorting_run) <-> engine::sorting::
// SortingRunConfig. Absent optional fields take the engine struct's defaults; the reverse
// direction spells every default out for the result file.
//
// What comes from where:
//  - belt, chute, DEM settings, feed and feed box: as a transport run's (the feed rules of
//    transport_convert.h, the DEM settings of dem_settings_convert.h);
//  - the jet, the nozzle bar's outlets and the initial arrangement (nozzle bar, reject and
//    accept containers), and the optimiser's settings: the adjustment study config that
//    scenario_convert.h builds from the same scenario, with AdjustmentRunRef's population
//    and max_generations (min_generations lowered to max_generations when above it, so a
//    small CI optimiser is a valid GA);
//  - nozzle count and pitch from Scenario.sorter.nozzle_bar, air from Scenario.air, model
//    and valves from Scenario.sorting, each material's class from Scenario.materials.
//
// Our choice for the arrangement of the warm-up under OPTIMISE (Scenario.sorter has no
// accept x and no timing): the accept opening centred where a particle leaving the edge at
// the belt velocity lands without drag, x = v sqrt(2 |z_accept| / g); pulses of
// kWarmupActivationDuration from x_A = kWarmupActivationX. Fates count only after the
// optimiser has replaced them.
//
// The scenario is assumed validated (server/sorting_validation.h); what is mapped here is
// refused again with a message naming the field when it cannot be mapped at all.
#pragma once

#include "scenario/asset_policy.h"

#include <string>

#include "engine/sorting/run/sorting_config.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

inline constexpr double kWarmupActivationX = 0.03;         // m (the engine tests' initial x_A)
inline constexpr double kWarmupActivationDuration = 5e-3;  // s (about the seed's optimised 4.4 ms)

// x of the undeflected landing point at the accept opening's height, m.
double BallisticAcceptX(double belt_velocity, double accept_z, double gravity);

// threads = 0 stays 0 (the caller picks the worker's cores).
// The grid field (jet.grid_file) is resolved and read under `assets` (asset_policy.h: the
// default refuses every path; sorter-sim passes LocalFiles()).
bool ToSortingRunConfig(const v1::Scenario& scenario, engine::sorting::SortingRunConfig* out, std::string* error,
                        const AssetPolicy& assets = AssetPolicy{});

// The scenario that describes `config` completely. `original` supplies what the config
// does not carry (name, description, material records, the feeds' clump library names).
v1::Scenario FromSortingRunConfig(const engine::sorting::SortingRunConfig& config, const v1::Scenario& original);

}  // namespace sorter::scenario
