#include "storage/checkpoint_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "storage/hdf5_handle.h"
#include "storage/hdf5_io.h"

namespace sorter::storage {
namespace {

constexpr const char* kFormat = "sorter-checkpoint";

std::string Hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

Status ReadString(hid_t obj, const char* name, std::string* out) {
  if (H5Aexists(obj, name) <= 0) return Status::Corruption(std::string("checkpoint: no attribute ") + name);
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return H5Error(std::string("open attribute ") + name);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) {
    return Status::Corruption(std::string("checkpoint: attribute ") + name + " is not a string");
  }
  if (H5Tis_variable_str(type.get()) > 0) {
    // Read with the stored type (its character set included): HDF5 converts no vlen
    // string between ASCII and UTF-8.
    char* p = nullptr;
    if (H5Aread(attr.get(), type.get(), &p) < 0) return H5Error(std::string("read attribute ") + name);
    *out = p != nullptr ? p : "";
    H5free_memory(p);
    return Status::Ok();
  }
  std::string buf(H5Tget_size(type.get()), '\0');
  if (!buf.empty() && H5Aread(attr.get(), type.get(), buf.data()) < 0) {
    return H5Error(std::string("read attribute ") + name);
  }
  if (const size_t nul = buf.find('\0'); nul != std::string::npos) buf.resize(nul);
  *out = std::move(buf);
  return Status::Ok();
}

Status ReadNumber(hid_t obj, const char* name, double* out) {
  if (H5Aexists(obj, name) <= 0) return Status::Corruption(std::string("checkpoint: no attribute ") + name);
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return H5Error(std::string("open attribute ") + name);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = type.ok() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    return Status::Corruption(std::string("checkpoint: attribute ") + name + " is not a number");
  }
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out) < 0) return H5Error(std::string("read attribute ") + name);
  return Status::Ok();
}

// Under the Hdf5Lock.
Status ReadAttributes(hid_t file, CheckpointInfo* info) {
  std::string format, checksum;
  double version = 0, attempt = 0, state_version = 0, size = 0;
  if (Status s = ReadString(file, "format", &format); !s.ok()) return s;
  if (format != kFormat) return Status::Corruption("not a checkpoint file (format \"" + format + "\")");
  if (Status s = ReadNumber(file, "format_version", &version); !s.ok()) return s;
  if (version != kCheckpointFormatVersion) {
    return Status::Corruption("checkpoint format_version " + std::to_string(version) + ", this build reads " +
                              std::to_string(kCheckpointFormatVersion));
  }
  CheckpointInfo out;
  if (Status s = ReadString(file, "job_id", &out.job_id); !s.ok()) return s;
  if (Status s = ReadNumber(file, "attempt", &attempt); !s.ok()) return s;
  if (Status s = ReadNumber(file, "simulated_time", &out.simulated_time); !s.ok()) return s;
  if (Status s = ReadString(file, "engine_version", &out.engine_version); !s.ok()) return s;
  if (Status s = ReadNumber(file, "state_format_version", &state_version); !s.ok()) return s;
  if (Status s = ReadString(file, "checksum", &checksum); !s.ok()) return s;
  if (Status s = ReadNumber(file, "size", &size); !s.ok()) return s;
  uint64_t sum = 0;
  int used = 0;
  if (checksum.size() != 16 || std::sscanf(checksum.c_str(), "%" SCNx64 "%n", &sum, &used) != 1 || used != 16) {
    return Status::Corruption("checkpoint: checksum attribute \"" + checksum + "\" is not 16 hex digits");
  }
  if (!(size >= 0 && size < 9007199254740992.0)) return Status::Corruption("checkpoint: bad size attribute");
  out.attempt = static_cast<int>(attempt);
  out.state_format_version = static_cast<int>(state_version);
  out.checksum = sum;
  out.size = static_cast<uint64_t>(size);
  *info = std::move(out);
  return Status::Ok();
}

}  // namespace

uint64_t CheckpointChecksum(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

Status WriteCheckpointFile(const std::string& path, const CheckpointInfo& info, std::string_view state) {
  if (path.empty()) return Status::InvalidArgument("checkpoint path is empty");
  const std::string tmp = path + ".tmp";
  {
    Hdf5Lock lock;
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (!fapl.ok() || H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0 ||
        H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0) {
      return H5Error("file access list");
    }
    const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
    if (f < 0) return H5Error("create " + tmp);
    Status s;
    {
      const hsize_t dims[1] = {static_cast<hsize_t>(state.size())};
      Hid space(H5Screate_simple(1, dims, nullptr), H5Sclose);
      Hid data(space.ok() ? H5Dcreate2(f, "state", H5T_STD_U8LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
                          : -1,
               H5Dclose);
      if (!space.ok() || !data.ok()) {
        s = H5Error("create /state in " + tmp);
      } else if (!state.empty() &&
                 H5Dwrite(data.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, state.data()) < 0) {
        s = H5Error("write /state in " + tmp);
      }
    }  // the dataset closes here, before the file
    if (s.ok()) s = WriteStringAttribute(f, "format", kFormat);
    if (s.ok()) s = WriteNumberAttribute(f, "format_version", kCheckpointFormatVersion);
    if (s.ok()) s = WriteStringAttribute(f, "job_id", info.job_id);
    if (s.ok()) s = WriteNumberAttribute(f, "attempt", info.attempt);
    if (s.ok()) s = WriteNumberAttribute(f, "simulated_time", info.simulated_time);
    if (s.ok()) s = WriteStringAttribute(f, "engine_version", info.engine_version);
    if (s.ok()) s = WriteNumberAttribute(f, "state_format_version", info.state_format_version);
    // 64 bits do not fit a float64 exactly (FORMAT.md): hex digits.
    if (s.ok()) s = WriteStringAttribute(f, "checksum", Hex64(CheckpointChecksum(state)));
    if (s.ok()) s = WriteNumberAttribute(f, "size", static_cast<double>(state.size()));
    if (s.ok() && H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) s = H5Error("flush " + tmp);
    // H5F_CLOSE_SEMI: a close with an object still open fails instead of being deferred.
    if (H5Fclose(f) < 0 && s.ok()) s = H5Error("close " + tmp);
    if (!s.ok()) {
      ::unlink(tmp.c_str());
      return s;
    }
  }
  if (Status s = PublishFile(tmp, path); !s.ok()) {
    ::unlink(tmp.c_str());
    return s;
  }
  return Status::Ok();
}

Status ReadCheckpointInfo(const std::string& path, CheckpointInfo* info) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::NotFound("no checkpoint " + path);
  Hdf5Lock lock;
  Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::Corruption("checkpoint " + path + " does not open as HDF5");
  return ReadAttributes(file.get(), info);
}

Status ReadCheckpointFile(const std::string& path, CheckpointInfo* info, std::string* state) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::NotFound("no checkpoint " + path);
  Hdf5Lock lock;
  Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::Corruption("checkpoint " + path + " does not open as HDF5");
  CheckpointInfo in;
  if (Status s = ReadAttributes(file.get(), &in); !s.ok()) return s;
  if (H5Lexists(file.get(), "state", H5P_DEFAULT) <= 0) return Status::Corruption("checkpoint: no /state");
  Hid data(H5Dopen2(file.get(), "state", H5P_DEFAULT), H5Dclose);
  Hid space(data.ok() ? H5Dget_space(data.get()) : -1, H5Sclose);
  if (!data.ok() || !space.ok()) return H5Error("open /state in " + path);
  Hid type(H5Dget_type(data.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_INTEGER || H5Tget_size(type.get()) != 1 ||
      H5Sget_simple_extent_ndims(space.get()) != 1) {
    return Status::Corruption("checkpoint: /state is not a 1-D uint8 dataset");
  }
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  if (n != in.size) {
    return Status::Corruption("checkpoint: /state holds " + std::to_string(n) + " bytes, the size attribute says " +
                              std::to_string(in.size));
  }
  std::string bytes(static_cast<size_t>(n), '\0');
  if (n > 0 && H5Dread(data.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0) {
    return H5Error("read /state in " + path);
  }
  if (CheckpointChecksum(bytes) != in.checksum) {
    return Status::Corruption("checkpoint: the state's checksum does not match (" + Hex64(CheckpointChecksum(bytes)) +
                              " vs " + Hex64(in.checksum) + ")");
  }
  *info = std::move(in);
  *state = std::move(bytes);
  return Status::Ok();
}

}  // namespace sorter::storage
