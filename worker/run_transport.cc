// PLACEHOLDER until the transport run kind lands.
#include "worker/run_common.h"

namespace sorter::worker {

Status RunTransportJob(const v1::Scenario&, const RunRequest&, engine::RunObserver&, v1::Results*) {
  return Status::Internal("transport runs: not built yet");
}

}  // namespace sorter::worker
