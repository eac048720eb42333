// The parts of a transport study's checkpoint that are not a point's DEM state
// (docs/checkpoints.md): the header (where the study stands, what it belongs to) and the
// result rows of the points already finished. transport_study.cc writes a point's live
// state (world, inlet, edge counter, crossings, samples) after these.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/state_stream.h"
#include "engine/dem/transport/transport_study.h"

namespace sorter::engine::dem {

inline constexpr const char* kTransportStateKind = "transport-study";
// Bumped whenever what a transport checkpoint holds changes.
inline constexpr uint32_t kTransportStateVersion = 1;

struct TransportStateHeader {
  std::string engine_version;
  uint32_t version = 0;
  int64_t point = 0;        // index of the point in progress (mass flow major, velocity minor)
  int64_t point_count = 0;
  int64_t step = 0;         // steps of that point completed
  int64_t step_count = 0;   // steps of a point
  double time = 0.0;        // s, simulated time of that point
  int32_t threads = 0;
  uint64_t fingerprint = 0;
};

// Every config value the study reads (threads apart: a resumed study takes them from the
// state; snapshots apart: studies that write them take no checkpoints).
uint64_t TransportConfigFingerprint(const TransportStudyConfig& c);

void WriteTransportHeader(const TransportStateHeader& h, StateWriter* w);
// Refuses another engine version or layout with a message naming both.
EngineError ReadTransportHeader(StateReader* r, TransportStateHeader* h);

// The rows of the finished points (and the time series of the point in progress); wall
// times included as they were measured.
void WriteTransportRows(const TransportStudyResult& rows, StateWriter* w);
bool ReadTransportRows(StateReader* r, TransportStudyResult* rows);

}  // namespace sorter::engine::dem
