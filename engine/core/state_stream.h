// A run's whole state as bytes, for checkpoints (docs/checkpoints.md): a small binary
// writer and reader of PODs, vectors of PODs, strings, fixed-size Eigen values and
// std::mt19937_64, with a format version and a checksum. Standard library only (the Eigen
// helpers are templates on the value's data()), so every engine part can use it.
//
// Layout (native byte order, which the header records; a reader on a host of the other
// order refuses the bytes):
//
//   "SRTSTATE"  uint32 format version  uint32 0x01020304  string kind
//   ... payload: what the owner wrote, in the order it wrote it ...
//   uint64 checksum (FNV-1a 64 of every byte before it)
//
// Strings and vectors are a uint64 count followed by the elements. Section(tag) writes a
// tag the reader checks by name: a reader that has drifted from the writer (a field added
// on one side only) stops at the next section with a message that names it, instead of
// reading garbage.
//
// The reader never throws and never reads past the end: a count larger than the bytes
// left, a wrong tag or a short read sets the error once, and every later read fails (the
// owner checks ok() or the EngineError of Finish()). Nothing in the format is wall-clock
// time, so the same state always gives the same bytes (the checkpoint tests compare them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/core/engine_error.h"

namespace sorter::engine {

// Bumped whenever the framing above changes. What the payload holds is versioned by its
// owner (the run writes kEngineVersion and its own layout version into it).
inline constexpr uint32_t kStateFormatVersion = 1;

// FNV-1a, 64 bit.
uint64_t StateChecksum(std::string_view bytes);

class StateWriter {
 public:
  // `kind` names what the bytes hold ("sorting-run"); the reader must ask for the same.
  explicit StateWriter(std::string_view kind);

  void Section(std::string_view tag) { String(tag); }
  template <typename T>
  void Pod(const T& value) {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T>, "Pod: plain values only");
    Raw(&value, sizeof value);
  }
  void Bool(bool value) { Pod<uint8_t>(value ? 1 : 0); }
  void Size(size_t n) { Pod<uint64_t>(n); }
  void String(std::string_view s) {
    Size(s.size());
    Raw(s.data(), s.size());
  }
  // Fixed-size Eigen matrices and vectors (and a quaternion's coeffs()): the coefficients.
  template <typename M>
  void Dense(const M& m) {
    static_assert(M::SizeAtCompileTime > 0, "Dense: fixed-size Eigen values only");
    for (int i = 0; i < M::SizeAtCompileTime; ++i) Pod<double>(m.data()[i]);
  }
  // The generator's full state, through its standard stream operator (text).
  void Rng(const std::mt19937_64& rng);

  template <typename T>
  void PodVector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T> && !std::is_same_v<T, bool>,
                  "PodVector: plain values only");
    Size(v.size());
    if (!v.empty()) Raw(v.data(), v.size() * sizeof(T));
  }
  template <typename M>
  void DenseVector(const std::vector<M>& v) {
    Size(v.size());
    for (const M& m : v) Dense(m);
  }
  // Any vector, one element at a time: write(*this, element).
  template <typename T, typename F>
  void Vector(const std::vector<T>& v, F&& write) {
    Size(v.size());
    for (const T& x : v) write(*this, x);
  }

  size_t size() const { return bytes_.size(); }
  // The bytes with the checksum appended; the writer is empty afterwards.
  std::string Finish();

 private:
  void Raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class StateReader {
 public:
  StateReader() = default;
  // Checks the magic, format version, byte order, kind and checksum; InvalidConfig
  // "state: ..." naming what is wrong. `bytes` must outlive the reader.
  static EngineError Open(std::string_view bytes, std::string_view kind, StateReader* out);

  bool ok() const { return error_.empty(); }
  // Sets the error (the first one wins) and returns false: for the owner's own checks.
  bool Fail(const std::string& message);
  // InvalidConfig "state: <first error> (in section <last tag>)", or Ok.
  EngineError error() const;
  // Ok only when every byte of the payload was read and nothing failed.
  EngineError Finish();

  bool Section(std::string_view tag);
  template <typename T>
  bool Pod(T* value) {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T>, "Pod: plain values only");
    return Raw(value, sizeof *value);
  }
  bool Bool(bool* value);
  // A count; `element_bytes` (>= 1) lets it be checked against the bytes left.
  bool Size(size_t* n, size_t element_bytes = 1);
  bool String(std::string* s);
  template <typename M>
  bool Dense(M* m) {
    static_assert(M::SizeAtCompileTime > 0, "Dense: fixed-size Eigen values only");
    for (int i = 0; i < M::SizeAtCompileTime; ++i) {
      if (!Pod<double>(&m->data()[i])) return false;
    }
    return true;
  }
  bool Rng(std::mt19937_64* rng);

  template <typename T>
  bool PodVector(std::vector<T>* v) {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T> && !std::is_same_v<T, bool>,
                  "PodVector: plain values only");
    size_t n = 0;
    if (!Size(&n, sizeof(T))) return false;
    v->resize(n);
    return n == 0 || Raw(v->data(), n * sizeof(T));
  }
  template <typename M>
  bool DenseVector(std::vector<M>* v) {
    size_t n = 0;
    if (!Size(&n, sizeof(double) * M::SizeAtCompileTime)) return false;
    v->resize(n);
    for (M& m : *v) {
      if (!Dense(&m)) return false;
    }
    return true;
  }
  // Any vector: read(*this, &element) for each; min_element_bytes bounds the count.
  template <typename T, typename F>
  bool Vector(std::vector<T>* v, F&& read, size_t min_element_bytes = 1) {
    size_t n = 0;
    if (!Size(&n, min_element_bytes)) return false;
    v->clear();
    v->resize(n);
    for (T& x : *v) {
      if (!read(*this, &x)) return false;
    }
    return ok();
  }

  size_t remaining() const { return end_ - pos_; }

 private:
  bool Raw(void* p, size_t n);
  std::string_view data_;
  size_t pos_ = 0, end_ = 0;  // payload [pos_, end_): the checksum excluded
  std::string error_;
  std::string section_;
};

// The opening of a run's state: section `tag`, the engine version that wrote it and the
// run's own layout version. The reader refuses another engine version or layout with a
// message naming both (e.g. "sorting state layout 2, this engine reads 3"); `what` names
// the layout's owner in it. *engine_version receives the version read.
void WriteVersionedSection(StateWriter* w, std::string_view tag, uint32_t layout_version);
bool ReadVersionedSection(StateReader* r, std::string_view tag, std::string_view what, uint32_t layout_version,
                          std::string* engine_version);

}  // namespace sorter::engine
