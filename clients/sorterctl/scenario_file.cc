#include "clients/sorterctl/scenario_file.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace sorter::cli {
namespace {

namespace pbutil = google::protobuf::util;

// A JobSpec file is an object with a "scenario" key; Scenario has no field of that name.
// Anything that is not a JSON object is left to the Scenario parser to report.
bool LooksLikeJobSpec(std::string_view json) {
  google::protobuf::Struct object;
  if (!pbutil::JsonStringToMessage(json, &object).ok()) return false;
  return object.fields().count("scenario") > 0;
}

bool Parse(std::string_view json, google::protobuf::Message* message, std::string* error) {
  const auto status = pbutil::JsonStringToMessage(json, message);
  if (status.ok()) return true;
  // protobuf appends an excerpt of the input around the error; keep it, without the blank tail.
  *error = std::string(status.message());
  if (error->empty()) *error = status.ToString();
  error->erase(error->find_last_not_of(" \t\r\n") + 1);
  return false;
}

}  // namespace

bool ParseJobSpecJson(std::string_view json, v1::JobSpec* spec, std::string* error) {
  spec->Clear();
  if (json.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    *error = "empty file; expected a sorter.v1.Scenario or sorter.v1.JobSpec in JSON";
    return false;
  }
  if (LooksLikeJobSpec(json)) return Parse(json, spec, error);
  return Parse(json, spec->mutable_scenario(), error);
}

bool ReadJobSpecFile(const std::string& path, v1::JobSpec* spec, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    *error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  std::string message;
  if (!ParseJobSpecJson(text.str(), spec, &message)) {
    *error = path + ": " + message;
    return false;
  }
  return true;
}

}  // namespace sorter::cli
