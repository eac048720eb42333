// sorter.v1.SceneRun (scene.proto) <-> engine::dem::SceneRunConfig: the scene run kind's
// part of the one place where the API meets the engine. Shape names become indices, library
// templates and STL meshes are loaded here (errors name the field: STL files are read on
// the worker), absent fields take the defaults documented in scene.proto.
#pragma once

#include <string>

#include "engine/dem/scene/scene_run.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::worker {

// False with *error naming the field ("scenario.scene.shapes[2].library_template: ...")
// for what cannot be mapped. The engine checks the rest (overlaps, pairs, the step).
bool ToSceneRunConfig(const v1::Scenario& scenario, engine::dem::SceneRunConfig* out, std::string* error);

// The submitted scenario with every default of the scene spelled out (DEM settings with the
// whole pair table, gravity, sample and snapshot intervals, shape densities).
v1::Scenario FromSceneRunConfig(const engine::dem::SceneRunConfig& config, const v1::Scenario& submitted);

}  // namespace sorter::worker
