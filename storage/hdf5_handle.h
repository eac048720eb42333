// What every HDF5 user in storage/ shares: one process-wide lock around HDF5 calls and an
// owner for HDF5 identifiers. One lock for all files: a serial (non-thread-safe) HDF5
// build corrupts its global state under concurrent calls from any two files, and on a
// thread-safe build the lock only duplicates HDF5's own.
#pragma once

#include <hdf5.h>

#include <mutex>
#include <utility>

namespace sorter::storage {

// Held around every block of HDF5 calls. It also silences HDF5's error printing, per
// thread, because a thread-safe HDF5 build (Debian's is one) keeps a separate error stack,
// with printing on, per thread; errors come back as a Status instead.
class Hdf5Lock {
 public:
  Hdf5Lock();

 private:
  std::lock_guard<std::mutex> lock_;
};

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Hid() { Reset(); }
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;

  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  void Reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

}  // namespace sorter::storage
