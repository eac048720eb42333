// Protobuf's JSON mapping for --format json: indented, proto field names, default values
// printed (a script sees every field).
#pragma once

#include <google/protobuf/message.h>

#include <string>

namespace sorter::cli {

// Ends in a newline.
std::string ToJson(const google::protobuf::Message& message);

}  // namespace sorter::cli
