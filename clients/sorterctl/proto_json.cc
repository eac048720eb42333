#include "clients/sorterctl/proto_json.h"

#include <google/protobuf/util/json_util.h>

namespace sorter::cli {

std::string ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) return "{\"error\": \"cannot print " + message.GetTypeName() + " as JSON\"}\n";
  if (json.empty() || json.back() != '\n') json += '\n';
  return json;
}

}  // namespace sorter::cli
