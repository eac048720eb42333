// Protobuf's JSON mapping for --format json: indented, lowerCamelCase field names (the same
// as the HTTP API's and sorter-sim's), default values printed (a script sees every field).
#pragma once

#include <google/protobuf/message.h>

#include <string>

namespace sorter::cli {

// Ends in a newline.
std::string ToJson(const google::protobuf::Message& message);
// The same on one line (JSON Lines, for a stream of messages such as `watch --format json`).
std::string ToJsonLine(const google::protobuf::Message& message);

}  // namespace sorter::cli
