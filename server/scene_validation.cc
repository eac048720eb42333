// PLACEHOLDER until the scene run kind lands.
#include "server/scene_validation.h"

namespace sorter::server {

void CheckScene(Checker& c, const std::string& path, const v1::SceneRun&, const v1::Scenario&) {
  c.Fail(path, "scene runs are not built yet");
}

}  // namespace sorter::server
