// Validation of the sorting run kind (scenario.run.sorting_run, PHYSICS.md §5, §7): every
// field's range named by its path, and the rules that need the whole scenario (written
// out in proto/sorter/v1/sorting.proto above SortingRun):
//  - the feed, pair table, DEM settings, feed box and chute as a transport run's
//    (transport_validation.h is reused on a TransportRun holding those four fields);
//  - Scenario.sorting.model and .valve_mode required, every feed material's class set;
//  - the nozzle bar inside the domain and covering the belt, the containers clear of the
//    belt slab (engine/adjust/sorter_geometry_2d.h quads and QuadGap, the engine's own
//    geometry, so the server and the engine cannot disagree on a shape);
//  - a tracking frame rate that sees every particle at least twice in the camera area;
//  - explicit particles naming feed materials and templates that exist.
// Checks run on effective values (absent = the engine's default, sorting_config.h), so a
// default that does not fit the rest of the scenario is reported too.
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

inline constexpr int kMaxSortingParticles = 10000;
// m: the belt as a solid for the geometry rules, x in [-belt length, 0], z in [-0.01, 0]
// (our choice: a belt and its support a centimetre thick).
inline constexpr double kBeltSlabThickness = 0.01;

// The fastest particle the tracking rule allows for: 1.5 v_belt + 0.5 m/s, m/s. Above the
// seed's fastest edge velocities (PHYSICS.md §8: at most 2.42 m/s at 2.9 m/s belt).
double TrackingMaxParticleVelocity(double belt_velocity);
// Hz: 2 v_max / camera_length, the rate at which a particle crossing the camera area at
// v_max is in at least two frames.
double TrackingMinimumFrameRate(double belt_velocity, double camera_length);

// Templates in a built-in clump library (data/clumps), 0 for an unknown name. The server
// does not link the DEM library; tests/server checks that these counts match the engine's.
int BuiltinClumpTemplateCountForValidation(const std::string& library);

// `path` is the path of the SortingRun, "<scenario path>.sorting_run": the scenario's own
// fields (sorter, sorting, materials) are named under what precedes its last '.'.
void CheckSortingRun(Checker& c, const std::string& path, const v1::SortingRun& run, const v1::Scenario& scenario);

}  // namespace sorter::scenario
