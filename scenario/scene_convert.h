// sorter.v1.SceneRun (scene.proto) <-> engine::dem::SceneRunConfig: the scene run kind's
// part of the one place where the API meets the engine. Shape names become indices, library
// templates and STL meshes are loaded here (errors name the field: STL files are read on
// the worker), absent fields take the defaults documented in scene.proto.
#pragma once

#include "scenario/asset_policy.h"

#include <string>

#include "engine/dem/scene/scene_run.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// False with *error naming the field ("scenario.scene.shapes[2].library_template: ...")
// for what cannot be mapped. The engine checks the rest (overlaps, pairs, the step).
// Mesh files (stl_path) are resolved and read under `assets` (asset_policy.h: the
// default refuses every path; sorter-sim passes LocalFiles()).
bool ToSceneRunConfig(const v1::Scenario& scenario, engine::dem::SceneRunConfig* out, std::string* error,
                      const AssetPolicy& assets = AssetPolicy{});

// The submitted scenario with every default of the scene spelled out (DEM settings with the
// whole pair table, gravity, sample and snapshot intervals, shape densities).
v1::Scenario FromSceneRunConfig(const engine::dem::SceneRunConfig& config, const v1::Scenario& submitted);

}  // namespace sorter::scenario
