#include "storage/hdf5_handle.h"

namespace sorter::storage {
namespace {

std::mutex& Hdf5Mutex() {
  static std::mutex mu;
  return mu;
}

}  // namespace

Hdf5Lock::Hdf5Lock() : lock_(Hdf5Mutex()) {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

}  // namespace sorter::storage
