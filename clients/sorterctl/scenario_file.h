// Scenario files: protobuf's JSON mapping of a sorter.v1.Scenario (scenarios/*.json), or
// of a whole sorter.v1.JobSpec when the top-level object has a "scenario" key.
#pragma once

#include <string>
#include <string_view>

#include "sorter/v1/job.pb.h"

namespace sorter::cli {

// Parses `json` into `spec`. On failure returns false and sets `error` to protobuf's
// message, which names the offending field.
bool ParseJobSpecJson(std::string_view json, v1::JobSpec* spec, std::string* error);

// Reads and parses the file; `error` then starts with the path ("<path>: ...").
bool ReadJobSpecFile(const std::string& path, v1::JobSpec* spec, std::string* error);

}  // namespace sorter::cli
