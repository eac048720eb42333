// Transport study results (engine) -> sorter.v1.TransportResult; field for field, the
// rows keep the engine's order (points in belt velocity x mass flow order).
#pragma once

#include "engine/dem/transport/transport_study.h"
#include "sorter/v1/transport.pb.h"

namespace sorter::worker {

v1::TransportResult ToTransportResult(const engine::dem::TransportStudyResult& result);

}  // namespace sorter::worker
