#include "storage/hdf5_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "storage/hdf5_handle.h"

namespace sorter::storage {
namespace {

herr_t InnermostError(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

Status Fsync(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return ErrnoError("open " + path + " for fsync");
  const int rc = ::fsync(fd);
  ::close(fd);
  return rc == 0 ? Status::Ok() : ErrnoError("fsync " + path);
}

}  // namespace

Status H5Error(const std::string& what) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, InnermostError, &detail);
  return Status::IoError("hdf5: " + what + (detail.empty() ? "" : ": " + detail));
}

Status ErrnoError(const std::string& what) { return Status::IoError(what + ": " + std::strerror(errno)); }

Status WriteStringAttribute(hid_t obj, const char* name, const std::string& value) {
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    return H5Error("string type");
  }
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* text = value.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &text) < 0) return H5Error(std::string("write attribute ") + name);
  return Status::Ok();
}

Status WriteNumberAttribute(hid_t obj, const char* name, double value) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    return H5Error(std::string("write attribute ") + name);
  }
  return Status::Ok();
}

Status ReadNumberAttribute(hid_t obj, const char* name, double* out) {
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out) < 0) return H5Error(std::string("read attribute ") + name);
  return Status::Ok();
}

Status ReadStringAttribute(hid_t obj, const char* name, std::string* out) {
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return H5Error(std::string("open attribute ") + name);
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  char* text = nullptr;
  if (H5Aread(attr.get(), type.get(), &text) < 0) return H5Error(std::string("read attribute ") + name);
  *out = text ? text : "";
  H5free_memory(text);
  return Status::Ok();
}

Status WriteDataset(hid_t group, const char* name, hid_t file_type, hid_t mem_type, const void* data, size_t rows,
                    size_t cols) {
  const hsize_t dims[2] = {rows, cols};
  Hid space(H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr), H5Sclose);
  Hid set(H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!set.ok()) return H5Error(std::string("create dataset ") + name);
  if (rows > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    return H5Error(std::string("write dataset ") + name);
  return Status::Ok();
}

Status PublishFile(const std::string& tmp, const std::string& final_path) {
  if (Status s = Fsync(tmp, O_RDONLY); !s.ok()) return s;
  if (::rename(tmp.c_str(), final_path.c_str()) != 0) return ErrnoError("rename " + tmp + " to " + final_path);
  const std::string dir = std::filesystem::path(final_path).parent_path().string();
  return Fsync(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
}

}  // namespace sorter::storage
