// `sorterctl activations JOB [--nozzle N] [--csv]`: the nozzle log of a sorting job, paged
// through ListActivations to the end and printed page by page (a log of millions of rows
// never sits in memory at once).
#pragma once

#include <optional>
#include <string>

#include "clients/sorterctl/commands.h"

namespace sorter::cli {

struct ActivationsOptions {
  std::string job;
  std::optional<int> nozzle;  // only this nozzle's commands
  bool csv = false;           // CSV (proto field names, seconds) instead of the table
  int page_size = 10000;      // rows per ListActivations call, the server's maximum
};

// Table: "nozzle log of <job>: <n> rows[ of nozzle N]", then the table. CSV: the header
// and the rows only. An RPC error ends the listing with its exit code (rpc_error.h).
int RunActivations(Stub& stub, const GlobalOptions& global, const ActivationsOptions& options, const Console& console);

}  // namespace sorter::cli
