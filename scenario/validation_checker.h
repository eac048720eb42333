// The building blocks of request validation: intervals, the violation collector and
// field-path helpers, shared by the checks of every run kind (scenario_validation.cc,
// transport_validation.cc, scene_validation.cc).
#pragma once

#include <google/protobuf/descriptor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "scenario/asset_policy.h"
#include "storage/status.h"

namespace sorter::scenario {

// Shortest round-trip text of a double, in the notation a person would write:
// "0.0293", "2000000", "1e-07", "nan", "-inf".
std::string Num(double v);

// A real interval; `lo_name` labels a lower bound that is another field's value.
struct Interval {
  double lo;
  bool lo_closed;
  double hi;
  bool hi_closed;
  std::string lo_name = {};

  bool Contains(double v) const {
    // Written so that NaN fails: every comparison with NaN is false.
    const bool above = lo_closed ? (lo <= v) : (lo < v);
    const bool below = hi_closed ? (v <= hi) : (v < hi);
    return above && below;
  }
  std::string ToString() const;
};
inline Interval OC(double lo, double hi) { return {lo, false, hi, true}; }  // (lo, hi]
inline Interval CC(double lo, double hi) { return {lo, true, hi, true}; }   // [lo, hi]
inline Interval OO(double lo, double hi) { return {lo, false, hi, false}; } // (lo, hi)
inline Interval CO(double lo, double hi) { return {lo, true, hi, false}; }  // [lo, hi)

inline std::string Field(const std::string& path, const char* name) { return path + "." + name; }
inline std::string Index(const std::string& path, int i) { return path + "[" + std::to_string(i) + "]"; }

// Collects violations; one per field at most (the first rule a field breaks).
class Checker {
 public:
  Checker() = default;
  explicit Checker(const AssetPolicy& assets) : assets_(assets) {}

  void Fail(const std::string& path, const std::string& what);
  // Returns whether v is in the interval, so callers can skip dependent checks.
  bool Real(const std::string& path, double v, const Interval& iv, const char* unit);
  bool Int(const std::string& path, int64_t v, int64_t lo, int64_t hi, const std::string& lo_name = "");
  // A proto3 enum holds any int32 from the wire; only values this build knows pass.
  // `required`: the zero value (*_UNSPECIFIED) is refused too.
  void Enum(const std::string& path, int value, const google::protobuf::EnumDescriptor* type, bool required);
  // Returns whether the elements should be checked.
  bool MaxSize(const std::string& path, int size, int max, const char* noun);
  void Text(const std::string& path, const std::string& s, size_t max_chars);
  // A server path the scenario names (a mesh, a field): checked against the caller's
  // asset policy (asset_policy.h) without reading the file.
  void AssetPath(const std::string& path, const std::string& given);
  Status Result() const;

 private:
  AssetPolicy assets_;
  std::vector<std::string> errors_;
  int dropped_ = 0;
};

// [A-Za-z0-9_-]{1,64}.
bool IsMaterialName(const std::string& s);

}  // namespace sorter::scenario
