// Validation of the scene run kind (scenario.run.scene): every field's range, named by path.
#pragma once

#include <string>

#include "server/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::server {

void CheckScene(Checker& c, const std::string& path, const v1::SceneRun& run, const v1::Scenario& scenario);

}  // namespace sorter::server
