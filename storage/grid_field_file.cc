#include "storage/grid_field_file.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "storage/hdf5_handle.h"
#include "storage/hdf5_io.h"

namespace sorter::storage {
namespace {

constexpr const char* kFormat = "sorter-grid-field";
constexpr int kFormatVersion = 1;
constexpr const char* kUnits = "m, m/s";
constexpr const char* kFrame =
    "nozzle frame: origin at the nozzle centre midway between its outlets; x along the jet axis (air blows "
    "along +x), y across the bar, z = x cross y";


// Reads a string attribute stored either variable-length (ours) or fixed-length (h5py's
// np.bytes_), so that files touched up by hand still read.
Status ReadString(hid_t obj, const char* name, std::string* out) {
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return Status::Corruption(std::string("no attribute ") + name);
  Hid file_type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(file_type.get()) != H5T_STRING) return Status::Corruption(std::string("attribute ") + name + " is not a string");
  if (H5Tis_variable_str(file_type.get()) > 0) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5Tget_cset(file_type.get()));
    char* text = nullptr;
    if (H5Aread(attr.get(), type.get(), &text) < 0) return H5Error(std::string("read attribute ") + name);
    *out = text ? text : "";
    H5free_memory(text);
    return Status::Ok();
  }
  const size_t size = H5Tget_size(file_type.get());
  std::string buffer(size + 1, '\0');
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), size + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  if (H5Aread(attr.get(), type.get(), buffer.data()) < 0) return H5Error(std::string("read attribute ") + name);
  *out = buffer.c_str();
  return Status::Ok();
}

Status WriteArray(hid_t group, const char* name, const std::vector<double>& values, int rank, const hsize_t* dims,
                  const char* units) {
  Hid space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Hid set(H5Dcreate2(group, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!set.ok()) return H5Error(std::string("create dataset ") + name);
  if (H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    return H5Error(std::string("write dataset ") + name);
  return WriteStringAttribute(set.get(), "units", units);
}

// Reads a float dataset whose shape is `rank` dims; the dims come back in `dims`.
Status ReadArray(const std::string& path, hid_t group, const char* name, int rank, hsize_t* dims,
                 std::vector<double>* out) {
  const std::string where = path + ": /grid/" + name;
  Hid set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!set.ok()) return Status::Corruption(where + " is missing");
  Hid space(H5Dget_space(set.get()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != rank)
    return Status::Corruption(where + " must have rank " + std::to_string(rank));
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  Hid type(H5Dget_type(set.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT) return Status::Corruption(where + " is not a float dataset");
  out->assign(static_cast<size_t>(H5Sget_simple_extent_npoints(space.get())), 0.0);
  if (!out->empty() && H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) < 0)
    return H5Error("read " + where);
  return Status::Ok();
}

Status WriteContent(hid_t file, const GridFieldRecord& r) {
  Hid group(H5Gcreate2(file, "/grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return H5Error("create /grid");
  const hid_t g = group.get();
  if (Status s = WriteStringAttribute(g, "format", kFormat); !s.ok()) return s;
  if (Status s = WriteNumberAttribute(g, "format_version", kFormatVersion); !s.ok()) return s;
  if (Status s = WriteStringAttribute(g, "units", kUnits); !s.ok()) return s;
  if (Status s = WriteStringAttribute(g, "source", r.source); !s.ok()) return s;
  if (Status s = WriteStringAttribute(g, "frame", kFrame); !s.ok()) return s;
  const hsize_t nx = r.x.size(), ny = r.y.size(), nz = r.z.size();
  if (Status s = WriteArray(g, "x", r.x, 1, &nx, "m"); !s.ok()) return s;
  if (Status s = WriteArray(g, "y", r.y, 1, &ny, "m"); !s.ok()) return s;
  if (Status s = WriteArray(g, "z", r.z, 1, &nz, "m"); !s.ok()) return s;
  const hsize_t dims[4] = {nx, ny, nz, 3};
  return WriteArray(g, "u", r.u, 4, dims, "m/s");
}

}  // namespace

Status WriteGridFieldFile(const std::string& path, const GridFieldRecord& r) {
  if (r.x.empty() || r.y.empty() || r.z.empty()) return Status::InvalidArgument("grid field: an axis has no nodes");
  const size_t nodes = r.x.size() * r.y.size() * r.z.size();
  if (r.u.size() != 3 * nodes)
    return Status::InvalidArgument("grid field: u has " + std::to_string(r.u.size()) + " values, needs 3 nx ny nz = " +
                                   std::to_string(3 * nodes));
  if (r.source.find('\0') != std::string::npos) return Status::InvalidArgument("grid field: source holds a NUL byte");
  const std::string tmp = path + ".tmp";
  {
    Hdf5Lock lock;
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0 ||
        H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0)
      return H5Error("file access list");
    const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
    if (file < 0) return H5Error("create " + tmp);
    Status s = WriteContent(file, r);
    const bool closed = H5Fclose(file) >= 0;
    if (s.ok() && !closed) s = H5Error("close " + tmp);
    if (!s.ok()) {
      ::unlink(tmp.c_str());
      return s;
    }
  }
  return PublishFile(tmp, path);
}

Status ReadGridFieldFile(const std::string& path, GridFieldRecord* out) {
  Hdf5Lock lock;
  Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::NotFound("cannot open " + path + " as HDF5");
  Hid group(H5Gopen2(file.get(), "/grid", H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return Status::NotFound(path + ": no /grid group");
  const hid_t g = group.get();
  std::string format, units;
  // @format is optional, so that a file written by hand (h5py) to the documented layout
  // reads; present, it must be ours.
  if (H5Aexists(g, "format") > 0) {
    if (Status s = ReadString(g, "format", &format); !s.ok()) return Status::Corruption(path + ": /grid: " + s.message());
    if (format != kFormat)
      return Status::InvalidArgument(path + ": /grid@format is \"" + format + "\", not \"" + kFormat + "\"");
  }
  if (Status s = ReadString(g, "units", &units); !s.ok()) return Status::Corruption(path + ": /grid: " + s.message());
  if (units != kUnits)
    return Status::InvalidArgument(path + ": /grid@units is \"" + units + "\"; only \"" + kUnits +
                                   "\" (coordinates in m, velocity in m/s) is read");
  GridFieldRecord r;
  if (H5Aexists(g, "source") > 0) {
    if (Status s = ReadString(g, "source", &r.source); !s.ok()) return Status::Corruption(path + ": /grid: " + s.message());
  }
  hsize_t nx, ny, nz, dims[4];
  if (Status s = ReadArray(path, g, "x", 1, &nx, &r.x); !s.ok()) return s;
  if (Status s = ReadArray(path, g, "y", 1, &ny, &r.y); !s.ok()) return s;
  if (Status s = ReadArray(path, g, "z", 1, &nz, &r.z); !s.ok()) return s;
  if (Status s = ReadArray(path, g, "u", 4, dims, &r.u); !s.ok()) return s;
  if (dims[0] != nx || dims[1] != ny || dims[2] != nz || dims[3] != 3) {
    return Status::Corruption(path + ": /grid/u has shape (" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) +
                              ", " + std::to_string(dims[2]) + ", " + std::to_string(dims[3]) + "), needs (" +
                              std::to_string(nx) + ", " + std::to_string(ny) + ", " + std::to_string(nz) + ", 3)");
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace sorter::storage
