// The small HDF5 and file-system helpers every storage file shares: errors that name what
// failed, scalar attributes, and publishing a finished file under its final name. Callers
// hold the Hdf5Lock (hdf5_handle.h) around the HDF5 ones.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

#include "storage/hdf5_handle.h"
#include "storage/status.h"

namespace sorter::storage {

// IoError "hdf5: <what>: <innermost HDF5 message>". Call it right after the failing HDF5
// call: the next one clears the error stack.
Status H5Error(const std::string& what);
// IoError "<what>: <strerror(errno)>".
Status ErrnoError(const std::string& what);

Status WriteStringAttribute(hid_t obj, const char* name, const std::string& value);  // scalar UTF-8
Status WriteNumberAttribute(hid_t obj, const char* name, double value);              // scalar float64
Status ReadNumberAttribute(hid_t obj, const char* name, double* out);
Status ReadStringAttribute(hid_t obj, const char* name, std::string* out);

// A rows x cols (cols 0 = 1-D) dataset, contiguous.
Status WriteDataset(hid_t group, const char* name, hid_t file_type, hid_t mem_type, const void* data, size_t rows,
                    size_t cols);
// A dataset of any shape with exactly `values` elements into *out; Corruption otherwise.
template <class T>
Status ReadDataset(hid_t group, const char* name, hid_t mem_type, size_t values, std::vector<T>* out);

// fsync the file, rename it to final_path, fsync the folder: the final name appears only
// complete, and survives a crash once this returns.
Status PublishFile(const std::string& tmp, const std::string& final_path);

// --- template definitions ---

template <class T>
Status ReadDataset(hid_t group, const char* name, hid_t mem_type, size_t values, std::vector<T>* out) {
  Hid set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!set.ok()) return H5Error(std::string("open dataset ") + name);
  Hid space(H5Dget_space(set.get()), H5Sclose);
  if (static_cast<size_t>(H5Sget_simple_extent_npoints(space.get())) != values)
    return Status::Corruption(std::string("dataset ") + name + " has the wrong size");
  out->assign(values, T{});
  if (values > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) < 0)
    return H5Error(std::string("read dataset ") + name);
  return Status::Ok();
}

}  // namespace sorter::storage
