// The result of anything in engine/geometry that reads a file or checks user input (STL
// files, scene configs). STYLE.md §7: such failures come back as a value that names the
// problem, never as an exception or an assert; asserts are for programmer errors only.
#pragma once

#include <string>
#include <utility>

namespace sorter::engine::geometry {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // a config value or mesh that breaks a documented requirement
  kNotFound,         // a file that does not exist
  kCorruption,       // a file whose contents cannot be parsed (truncated, bad token)
  kIoError,          // the OS refused to read
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;  // empty when ok; otherwise names the problem and where it is

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status Corruption(std::string m) { return {StatusCode::kCorruption, std::move(m)}; }
  static Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
};

}  // namespace sorter::engine::geometry
