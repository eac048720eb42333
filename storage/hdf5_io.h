// The small HDF5 and file-system helpers every storage file shares: errors that name what
// failed, scalar attributes, and publishing a finished file under its final name. Callers
// hold the Hdf5Lock (hdf5_handle.h) around the HDF5 ones.
#pragma once

#include <hdf5.h>

#include <string>

#include "storage/status.h"

namespace sorter::storage {

// IoError "hdf5: <what>: <innermost HDF5 message>". Call it right after the failing HDF5
// call: the next one clears the error stack.
Status H5Error(const std::string& what);
// IoError "<what>: <strerror(errno)>".
Status ErrnoError(const std::string& what);

Status WriteStringAttribute(hid_t obj, const char* name, const std::string& value);  // scalar UTF-8
Status WriteNumberAttribute(hid_t obj, const char* name, double value);              // scalar float64

// fsync the file, rename it to final_path, fsync the folder: the final name appears only
// complete, and survives a crash once this returns.
Status PublishFile(const std::string& tmp, const std::string& final_path);

}  // namespace sorter::storage
