// engine::dem::SceneRunResult -> sorter.v1.SceneResult (scene.proto): the rows the result
// file stores as tables (storage/FORMAT.md, "Scene results").
#pragma once

#include "engine/dem/scene/scene_run.h"
#include "sorter/v1/scene.pb.h"

namespace sorter::worker {

// `config` names the shapes of the particle rows.
v1::SceneResult ToSceneResult(const engine::dem::SceneRunResult& result, const engine::dem::SceneRunConfig& config);

}  // namespace sorter::worker
