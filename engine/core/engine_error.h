// Errors a run can end with. Programmer errors are asserts; everything a user's scene can
// cause (a bad configuration the service did not catch, numerical trouble, cancellation)
// comes back as one of these, never as a crash.
#pragma once

#include <string>

namespace sorter::engine {

enum class EngineErrorKind {
  kNone = 0,
  kInvalidConfig,   // a value outside its allowed range; the message names it
  kNumerical,       // NaN/Inf or an unstable integration; the message names where and why
  kCancelled,       // RunObserver::ShouldStop() returned true
};

struct EngineError {
  EngineErrorKind kind = EngineErrorKind::kNone;
  std::string message;
  bool ok() const { return kind == EngineErrorKind::kNone; }
  static EngineError Ok() { return {}; }
  static EngineError Invalid(std::string m) { return {EngineErrorKind::kInvalidConfig, std::move(m)}; }
  static EngineError Numerical(std::string m) { return {EngineErrorKind::kNumerical, std::move(m)}; }
  static EngineError Cancelled() { return {EngineErrorKind::kCancelled, "cancelled"}; }
};

}  // namespace sorter::engine
