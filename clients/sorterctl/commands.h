// One function per subcommand. Each takes the stub and its options, writes to the
// console, and returns the process exit code (see rpc_error.h).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "clients/sorterctl/terminal.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::cli {

using Stub = v1::SorterService::StubInterface;

enum class Format { kTable, kJson, kCsv };

// "table", "json", "csv"; anything else is kTable (the command line validates).
Format ParseFormat(std::string_view name);

struct GlobalOptions {
  std::chrono::seconds rpc_timeout{30};  // deadline of every unary RPC
};

struct SubmitOptions {
  std::string scenario_file;
  std::string request_id;              // empty: a random one
  std::optional<int> priority;         // overrides the file's
  std::optional<std::string> label;    // overrides the file's
  bool watch = false;
  bool results = false;                // print the results once SUCCEEDED; implies watch
  bool no_cache = false;               // run even if an identical job already succeeded
  Format format = Format::kTable;
};

// In table format prints "job <id> queued" (or, for a result-cache hit, "job <id> served
// from the result cache (jobs/<source>)"; then the watch's final line and the result
// tables). A sweep's bar follows its points ("12/40 points done"); with --results its table
// is printed also when some points failed or it was cancelled. In json format stdout holds a single JSON document (the results with --results,
// else the last Job) and the human-readable lines go to stderr.
int RunSubmit(Stub& stub, const GlobalOptions& global, const SubmitOptions& options, const Console& console);

int RunWatch(Stub& stub, const std::string& id, Format format, const Console& console);

int RunGet(Stub& stub, const GlobalOptions& global, const std::string& id, Format format, const Console& console);

struct ListOptions {
  std::string state;        // "succeeded", "SUCCEEDED" or "JOB_STATE_SUCCEEDED"
  std::string kind;         // "adjustment"
  std::string parent;       // only the points of this sweep ("jobs/ID" or ID); empty = all jobs
  int page_size = 0;        // 0: the server's default
  std::string page_token;
  bool all = false;         // follow next_page_token to the end
  Format format = Format::kTable;
};

// "state=SUCCEEDED AND kind=adjustment"; either part may be absent.
std::string BuildListFilter(std::string_view state, std::string_view kind);

int RunList(Stub& stub, const GlobalOptions& global, const ListOptions& options, const Console& console);

int RunCancel(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console);

// DeleteResults: removes a finished job's result files (a sweep's with its points');
// prints "job <id> results removed".
int RunDeleteResults(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console);

// Uploads FILE as an asset of the caller's tenant and prints its digest ("sha256:<hex>"),
// which a scenario names as SceneMesh.stlAsset or JetField.gridAsset.
int RunUpload(Stub& stub, const GlobalOptions& global, const std::string& path, const Console& console);

// RetryJob: queues a DEAD_LETTER or FAILED job again; prints "job <id> JOB_STATE_QUEUED".
int RunRetry(Stub& stub, const GlobalOptions& global, const std::string& id, const Console& console);

int RunResults(Stub& stub, const GlobalOptions& global, const std::string& id, Format format, const Console& console);

int RunCapabilities(Stub& stub, const GlobalOptions& global, Format format, const Console& console);

// "sorterctl-" and 32 random hex digits.
std::string RandomRequestId();

}  // namespace sorter::cli
