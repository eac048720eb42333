// PLACEHOLDER: replaced by the real study.
#include "engine/dem/transport/transport_study.h"
namespace sorter::engine::dem {
EngineError RunTransportStudy(const TransportStudyConfig&, RunObserver&, TransportStudyResult*) {
  return EngineError::Invalid("transport: not built yet");
}
}  // namespace sorter::engine::dem
