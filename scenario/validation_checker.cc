#include "scenario/validation_checker.h"

#include <charconv>
#include <cmath>

#include "scenario/scenario_validation.h"

namespace sorter::scenario {
namespace {

// UTF-8 code points (proto3 strings are valid UTF-8 once parsed): "characters" in the
// proto comments means what a user counts, not bytes.
size_t CharCount(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

constexpr size_t kMaxMaterialNameChars = 64;

}  // namespace

std::string Num(double v) {
  char buf[400];  // fixed notation of the largest finite double fits
  const double mag = std::fabs(v);
  const bool fixed = v == 0 || (mag >= 1e-5 && mag < 1e7);
  const auto r = fixed ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Interval::ToString() const {
  const std::string low = lo_name.empty() ? Num(lo) : lo_name + " (" + Num(lo) + ")";
  return std::string(lo_closed ? "[" : "(") + low + ", " + Num(hi) + (hi_closed ? "]" : ")");
}

void Checker::Fail(const std::string& path, const std::string& what) {
  if (static_cast<int>(errors_.size()) < kMaxReportedViolations) {
    errors_.push_back(path + ": " + what);
  } else {
    ++dropped_;
  }
}

bool Checker::Real(const std::string& path, double v, const Interval& iv, const char* unit) {
  if (iv.Contains(v)) return true;
  std::string what = "must be in " + iv.ToString();
  if (unit[0] != '\0') what += std::string(" ") + unit;
  Fail(path, what + ", got " + Num(v));
  return false;
}

bool Checker::Int(const std::string& path, int64_t v, int64_t lo, int64_t hi, const std::string& lo_name) {
  if (lo <= v && v <= hi) return true;
  const std::string low = lo_name.empty() ? std::to_string(lo) : lo_name + " (" + std::to_string(lo) + ")";
  Fail(path, "must be in [" + low + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return false;
}

void Checker::Enum(const std::string& path, int value, const google::protobuf::EnumDescriptor* type, bool required) {
  const bool known = type->FindValueByNumber(value) != nullptr;
  if (known && (value != 0 || !required)) return;
  std::string allowed;
  for (int i = 0; i < type->value_count(); ++i) {
    if (type->value(i)->number() == 0) continue;
    if (!allowed.empty()) allowed += ", ";
    allowed += type->value(i)->name();
  }
  if (!required) allowed += " (or unset for the default)";
  if (!known) {
    Fail(path, "unknown value " + std::to_string(value) + "; allowed: " + allowed);
  } else {
    Fail(path, "required; allowed: " + allowed);
  }
}

bool Checker::MaxSize(const std::string& path, int size, int max, const char* noun) {
  if (size <= max) return true;
  Fail(path, "at most " + std::to_string(max) + " " + noun + ", got " + std::to_string(size));
  return false;
}

void Checker::Text(const std::string& path, const std::string& s, size_t max_chars) {
  const size_t n = CharCount(s);
  if (n <= max_chars) return;
  Fail(path, "at most " + std::to_string(max_chars) + " characters, got " + std::to_string(n));
}

Status Checker::Result() const {
  if (errors_.empty()) return Status::Ok();
  std::string msg;
  for (const std::string& e : errors_) {
    if (!msg.empty()) msg += "; ";
    msg += e;
  }
  if (dropped_ > 0) msg += "; ... and " + std::to_string(dropped_) + " more";
  return Status::InvalidArgument(msg);
}

// Not std::regex: see tests/storage/job_store_test.cc (GCC 12 false positive under
// -fsanitize with -Werror).
bool IsMaterialName(const std::string& s) {
  if (s.empty() || s.size() > kMaxMaterialNameChars) return false;
  for (char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-';
    if (!ok) return false;
  }
  return true;
}

void Checker::AssetPath(const std::string& path, const std::string& given) {
  std::string resolved, error;
  if (ResolveAssetPath(assets_, path, given, &resolved, &error)) return;
  if (static_cast<int>(errors_.size()) < kMaxReportedViolations) {
    errors_.push_back(error);  // already "path: rule"
  } else {
    ++dropped_;
  }
}

}  // namespace sorter::scenario
