// Checkpoint files (docs/checkpoints.md, FORMAT.md "Checkpoint files"): the opaque state
// bytes of a running job (engine/core/state_stream.h) in an HDF5 file, as one uint8
// dataset /state with the attributes that say whose state it is and whether it is intact.
//
// Written to "<path>.tmp", flushed, closed, fsynced and renamed over <path>, then the
// folder fsynced (PublishFile): a crash at any instant leaves either the previous
// checkpoint or the new one complete under <path>, never a mix. Readers verify the size
// and the checksum, so a file damaged after the fact is refused (Corruption), not resumed.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "storage/status.h"

namespace sorter::storage {

inline constexpr int kCheckpointFormatVersion = 1;

struct CheckpointInfo {
  std::string job_id;
  int attempt = 0;                // the attempt that wrote it
  double simulated_time = 0.0;    // s, where the run stood
  std::string engine_version;     // of the engine that wrote the state
  int state_format_version = 0;   // the state's own framing (engine kStateFormatVersion)
  uint64_t checksum = 0;          // CheckpointChecksum of the state bytes
  uint64_t size = 0;              // bytes of state
};

// FNV-1a 64 (the same function as the engine's StateChecksum).
uint64_t CheckpointChecksum(std::string_view bytes);

// Writes `state` with `info` (its checksum and size are computed here) to `path` by
// write-then-rename. IoError naming the step that failed; a failure leaves <path> as it was.
Status WriteCheckpointFile(const std::string& path, const CheckpointInfo& info, std::string_view state);

// Reads the attributes only (*info), NotFound when there is no file.
Status ReadCheckpointInfo(const std::string& path, CheckpointInfo* info);

// Reads and verifies: Corruption when the size or checksum does not match the attributes,
// or the layout is not a checkpoint's.
Status ReadCheckpointFile(const std::string& path, CheckpointInfo* info, std::string* state);

}  // namespace sorter::storage
