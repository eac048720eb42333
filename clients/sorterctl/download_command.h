// `sorterctl download ID [--out DIR] [--name NAME]`: one file of a finished job
// (GetResultFile), by default its HDF5 result file, into DIR under the server's file name.
// The bytes go to NAME.part first; an interrupted download resumes from the part's size
// when run again, and the file gets its final name only once the SHA-256 of the whole file
// equals the one the server announced (a mismatch removes the part: exit 1). A progress
// bar of bytes on stderr.
#pragma once

#include <string>

#include "clients/sorterctl/commands.h"

namespace sorter::cli {

struct DownloadOptions {
  std::string job;
  std::string out_dir = ".";
  std::string name;  // "" = the result file
};

// Prints the path written and its SHA-256. RPC errors: rpc_error.h exit codes.
int RunDownload(Stub& stub, const DownloadOptions& options, const Console& console);

}  // namespace sorter::cli
