// Following a job to its end (`watch`, `submit --watch`).
#pragma once

#include <ostream>
#include <string>

#include "clients/sorterctl/rpc_error.h"
#include "clients/sorterctl/terminal.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::cli {

struct WatchOutcome {
  int exit_code = exit_code::kOk;
  bool finished = false;  // the job reached a terminal state
  v1::Job job;            // the last state received
};

// 0 SUCCEEDED, 1 FAILED or DEAD_LETTER, 3 CANCELLED (any other state: 1).
int ExitCodeForJob(const v1::Job& job);

// Reads the WatchJob stream to its end (no deadline), drawing the progress on console.err
// (see RedrawPolicy), then writes FormatFinalLine to `final_line`. RPC errors are reported
// on console.err; a stream that ends before a terminal state counts as a transport error.
WatchOutcome WatchToEnd(v1::SorterService::StubInterface& stub, const std::string& id, const Console& console,
                        std::ostream& final_line);
// For scripts (`watch --format json`): every Job the stream brings as one JSON line
// (lowerCamelCase, ToJsonLine) on console.out, no progress bar and no final line (the last
// line is the terminal state); errors and exit codes as WatchToEnd.
WatchOutcome WatchToEndAsJsonLines(v1::SorterService::StubInterface& stub, const std::string& id,
                                   const Console& console);

}  // namespace sorter::cli
