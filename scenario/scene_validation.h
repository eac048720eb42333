// Validation of the scene run kind (scenario.run.scene): every field's range, named by path.
//
// What the server checks before queueing: ranges and sizes, shape references, exactly
// one shape source, library names, the step against the contact time (CheckDemSettings,
// naming the safe step), and that the pair table (Tab. 1 plus dem.pairs) has every pair
// the scene needs: each particle material with each particle material and each wall
// material. What only the worker can check, before any step (the job then fails with
// INVALID_ARGUMENT naming the field): template names inside a library, STL contents
// (a path is on the worker's machine), and initial overlaps (they need the clump shapes).
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

inline constexpr int kMaxSceneShapes = 256;
inline constexpr int kMaxSceneParticles = 20000;  // placement checks overlaps pairwise
inline constexpr int kMaxSceneWalls = 1000;       // plates + 6 per box + meshes (engine limit 1024)
inline constexpr double kMaxSceneSteps = 1e8;
inline constexpr double kMaxSceneRows = 1e6;      // time series rows
inline constexpr double kMaxSceneFrames = 1e4;    // snapshot frames
inline constexpr size_t kMaxStlTextBytes = 4u << 20;

void CheckScene(Checker& c, const std::string& path, const v1::SceneRun& run, const v1::Scenario& scenario);

}  // namespace sorter::scenario
