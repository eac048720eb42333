// PLACEHOLDER until the scene run kind lands.
#include "worker/run_common.h"

namespace sorter::worker {

Status RunSceneJob(const v1::Scenario&, const RunRequest&, engine::RunObserver&, v1::Results*) {
  return Status::Internal("scene runs: not built yet");
}

}  // namespace sorter::worker
