// HDF5 result files through the C API. Every HDF5 call happens under the process-wide
// Hdf5Lock (hdf5_handle.h).
#include "storage/result_file.h"

#include "storage/hdf5_handle.h"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <string_view>
#include <type_traits>
#include <utility>

namespace sorter::storage {

static_assert(std::is_same_v<hid_t, int64_t>, "ResultFile* keep hid_t as int64_t");

size_t Table::rows() const {
  if (!numeric.empty()) return numeric.front().values.size();
  if (!text.empty()) return text.front().values.size();
  return 0;
}

const NumericColumn* Table::FindNumeric(const std::string& name) const {
  for (const NumericColumn& c : numeric) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const TextColumn* Table::FindText(const std::string& name) const {
  for (const TextColumn& c : text) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

namespace {

herr_t InnermostError(unsigned n, const H5E_error2_t* err, void* data) {
  // Walking upward, entry 0 is the most specific failure (e.g. "truncated file: eof = ...").
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

// Must run before the next HDF5 API call, which clears the error stack.
Status H5Error(const std::string& what) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, InnermostError, &detail);
  std::string msg = "hdf5: " + what;
  if (!detail.empty()) msg += ": " + detail;
  return Status::IoError(msg);
}

Status ErrnoError(const std::string& what) {
  return Status::IoError(what + ": " + std::strerror(errno));
}

// Splits "/a/b" into {"a", "b"}; "/" gives {}. Rejects relative paths and empty parts so
// that "a//b" or "/a/" cannot silently name something else.
Status SplitPath(const std::string& path, std::vector<std::string>* parts) {
  parts->clear();
  if (path.empty() || path[0] != '/') {
    return Status::InvalidArgument("HDF5 path must be absolute: '" + path + "'");
  }
  if (path == "/") return Status::Ok();
  size_t start = 1;
  while (true) {
    const size_t slash = path.find('/', start);
    const std::string part =
        path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") {
      return Status::InvalidArgument("bad HDF5 path: '" + path + "'");
    }
    parts->push_back(part);
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return Status::Ok();
}

// Parent group path and leaf name of a non-root path.
Status SplitLeaf(const std::string& path, std::string* parent, std::string* leaf) {
  std::vector<std::string> parts;
  if (Status s = SplitPath(path, &parts); !s.ok()) return s;
  if (parts.empty()) return Status::InvalidArgument("path must name an object below '/'");
  *leaf = parts.back();
  *parent = path.substr(0, path.size() - leaf->size() - 1);
  if (parent->empty()) *parent = "/";
  return Status::Ok();
}

bool ValidName(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Link existence along the path; H5Lexists on "/a/b" is an error, not false, when "/a"
// itself is missing, hence the walk.
bool PathExists(hid_t file, const std::string& path) {
  std::vector<std::string> parts;
  if (!SplitPath(path, &parts).ok()) return false;
  std::string prefix;
  for (const std::string& p : parts) {
    prefix += "/" + p;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

// Opens an existing object of any kind; NotFound if the path does not exist.
Status OpenObject(hid_t file, const std::string& path, Hid* out, H5O_type_t* type) {
  std::vector<std::string> parts;
  if (Status s = SplitPath(path, &parts); !s.ok()) return s;
  if (!PathExists(file, path)) return Status::NotFound("no object '" + path + "' in file");
  hid_t id = H5Oopen(file, path.c_str(), H5P_DEFAULT);
  if (id < 0) return H5Error("open '" + path + "'");
  *out = Hid(id, H5Oclose);
  if (type != nullptr) {
    H5O_info_t info;
    if (H5Oget_info2(id, &info, H5O_INFO_BASIC) < 0) return H5Error("inspect '" + path + "'");
    *type = info.type;
  }
  return Status::Ok();
}

Status OpenGroup(hid_t file, const std::string& path, Hid* out) {
  H5O_type_t type;
  if (Status s = OpenObject(file, path, out, &type); !s.ok()) return s;
  if (type != H5O_TYPE_GROUP) return Status::InvalidArgument("'" + path + "' is not a group");
  return Status::Ok();
}

// Opens the group at `path`, creating it and any missing ancestors.
Status EnsureGroup(hid_t file, const std::string& path, Hid* out) {
  std::vector<std::string> parts;
  if (Status s = SplitPath(path, &parts); !s.ok()) return s;
  hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
  if (root < 0) return H5Error("open '/'");
  Hid cur(root, H5Gclose);
  std::string prefix;
  for (const std::string& p : parts) {
    prefix += "/" + p;
    const htri_t exists = H5Lexists(cur.get(), p.c_str(), H5P_DEFAULT);
    if (exists < 0) return H5Error("look up '" + prefix + "'");
    hid_t next;
    if (exists > 0) {
      H5O_info_t info;
      if (H5Oget_info_by_name2(cur.get(), p.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) {
        return H5Error("inspect '" + prefix + "'");
      }
      if (info.type != H5O_TYPE_GROUP) {
        return Status::InvalidArgument("'" + prefix + "' exists and is not a group");
      }
      next = H5Gopen2(cur.get(), p.c_str(), H5P_DEFAULT);
      if (next < 0) return H5Error("open group '" + prefix + "'");
    } else {
      next = H5Gcreate2(cur.get(), p.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (next < 0) return H5Error("create group '" + prefix + "'");
    }
    cur = Hid(next, H5Gclose);
  }
  *out = std::move(cur);
  return Status::Ok();
}

Status Utf8StringType(Hid* out) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return H5Error("copy string type");
  *out = Hid(t, H5Tclose);
  if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    return H5Error("make UTF-8 string type");
  }
  return Status::Ok();
}

Status ScalarSpace(Hid* out) {
  hid_t s = H5Screate(H5S_SCALAR);
  if (s < 0) return H5Error("create scalar dataspace");
  *out = Hid(s, H5Sclose);
  return Status::Ok();
}

// Variable-length C strings end at the first NUL; refuse rather than truncate silently.
Status CheckNoNul(std::string_view value, const std::string& where) {
  if (value.find('\0') != std::string_view::npos) {
    return Status::InvalidArgument(where + ": string contains a NUL byte");
  }
  return Status::Ok();
}

// Replaces an existing attribute: HDF5 cannot change an attribute's type in place.
Status DeleteAttributeIfPresent(hid_t obj, const std::string& name, const std::string& where) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) return H5Error("look up attribute " + where);
  if (exists > 0 && H5Adelete(obj, name.c_str()) < 0) return H5Error("replace attribute " + where);
  return Status::Ok();
}

Status WriteStringAttr(hid_t obj, const std::string& name, const std::string& value,
                       const std::string& where) {
  if (Status s = CheckNoNul(value, "attribute " + where); !s.ok()) return s;
  if (Status s = DeleteAttributeIfPresent(obj, name, where); !s.ok()) return s;
  Hid type, space;
  if (Status s = Utf8StringType(&type); !s.ok()) return s;
  if (Status s = ScalarSpace(&space); !s.ok()) return s;
  hid_t a = H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return H5Error("create attribute " + where);
  Hid attr(a, H5Aclose);
  const char* p = value.c_str();
  if (H5Awrite(a, type.get(), &p) < 0) return H5Error("write attribute " + where);
  return Status::Ok();
}

Status WriteScalarAttr(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                       const void* value, const std::string& where) {
  if (Status s = DeleteAttributeIfPresent(obj, name, where); !s.ok()) return s;
  Hid space;
  if (Status s = ScalarSpace(&space); !s.ok()) return s;
  hid_t a = H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return H5Error("create attribute " + where);
  Hid attr(a, H5Aclose);
  if (H5Awrite(a, mem_type, value) < 0) return H5Error("write attribute " + where);
  return Status::Ok();
}

// Reads a one-element string (attribute or dataset), variable or fixed length. The stored
// type doubles as the memory type, which sidesteps ASCII/UTF-8 character-set conversion
// for files written by other tools (h5py writes both).
template <typename ReadFn>
Status ReadOneString(hid_t type, hid_t space, ReadFn read, const std::string& where,
                     std::string* out) {
  if (H5Tget_class(type) != H5T_STRING) return Status::Corruption(where + " is not a string");
  if (H5Sget_simple_extent_npoints(space) != 1) {
    return Status::Corruption(where + " is not a single string");
  }
  const htri_t is_vlen = H5Tis_variable_str(type);
  if (is_vlen < 0) return H5Error("inspect " + where);
  if (is_vlen > 0) {
    char* p = nullptr;
    if (read(type, &p) < 0) return H5Error("read " + where);
    *out = p != nullptr ? p : "";
    H5free_memory(p);
    return Status::Ok();
  }
  const size_t size = H5Tget_size(type);
  std::string buf(size, '\0');
  if (size > 0 && read(type, buf.data()) < 0) return H5Error("read " + where);
  // Fixed-length strings are NUL- or space-padded.
  const bool space_pad = H5Tget_strpad(type) == H5T_STR_SPACEPAD;
  const size_t nul = buf.find('\0');
  if (nul != std::string::npos) buf.resize(nul);
  if (space_pad) {
    while (!buf.empty() && buf.back() == ' ') buf.pop_back();
  }
  *out = std::move(buf);
  return Status::Ok();
}

Status ReadStringAttr(hid_t obj, const std::string& name, const std::string& where,
                      std::string* out) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) return H5Error("look up attribute " + where);
  if (exists == 0) return Status::NotFound("no attribute " + where);
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) return H5Error("open attribute " + where);
  Hid attr(a, H5Aclose);
  Hid type(H5Aget_type(a), H5Tclose);
  Hid space(H5Aget_space(a), H5Sclose);
  if (!type.ok() || !space.ok()) return H5Error("inspect attribute " + where);
  return ReadOneString(
      type.get(), space.get(), [a](hid_t t, void* buf) { return H5Aread(a, t, buf); },
      "attribute " + where, out);
}

Status ReadNumberAttr(hid_t obj, const std::string& name, const std::string& where, double* out) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) return H5Error("look up attribute " + where);
  if (exists == 0) return Status::NotFound("no attribute " + where);
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) return H5Error("open attribute " + where);
  Hid attr(a, H5Aclose);
  Hid type(H5Aget_type(a), H5Tclose);
  Hid space(H5Aget_space(a), H5Sclose);
  if (!type.ok() || !space.ok()) return H5Error("inspect attribute " + where);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    return Status::Corruption("attribute " + where + " is not a number");
  }
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    return Status::Corruption("attribute " + where + " is not a single number");
  }
  if (H5Aread(a, H5T_NATIVE_DOUBLE, out) < 0) return H5Error("read attribute " + where);
  return Status::Ok();
}

// Optional descriptive attributes: missing means empty, anything else is an error.
Status ReadOptionalStringAttr(hid_t obj, const std::string& name, const std::string& where,
                              std::string* out) {
  Status s = ReadStringAttr(obj, name, where, out);
  if (s.code() == Status::Code::kNotFound) {
    out->clear();
    return Status::Ok();
  }
  return s;
}

Status Create1D(hid_t group, const std::string& name, hid_t file_type, size_t rows,
                const std::string& where, Hid* out) {
  const hsize_t dims[1] = {static_cast<hsize_t>(rows)};
  hid_t sp = H5Screate_simple(1, dims, nullptr);
  if (sp < 0) return H5Error("create dataspace for " + where);
  Hid space(sp, H5Sclose);
  hid_t d = H5Dcreate2(group, name.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0) return H5Error("create dataset " + where);
  *out = Hid(d, H5Dclose);
  return Status::Ok();
}

std::vector<std::string> SplitColumns(const std::string& list) {
  std::vector<std::string> out;
  if (list.empty()) return out;
  size_t start = 0;
  while (true) {
    const size_t comma = list.find(',', start);
    out.push_back(
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

herr_t CollectGroup(hid_t group, const char* name, const H5L_info_t* /*info*/, void* data) {
  H5O_info_t oinfo;
  // A dangling soft link has no object behind it: not a group, skip it.
  if (H5Oget_info_by_name2(group, name, &oinfo, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return 0;
  if (oinfo.type == H5O_TYPE_GROUP) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

Status FsyncPath(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return ErrnoError("open " + path + " for fsync");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) {
    errno = saved;
    return ErrnoError("fsync " + path);
  }
  return Status::Ok();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Writer

ResultFileWriter::~ResultFileWriter() {
  if (file_ >= 0) {
    Hdf5Lock lock;
    H5Fclose(file_);
    file_ = -1;
  }
  if (!committed_ && !tmp_path_.empty()) ::unlink(tmp_path_.c_str());
}

Status ResultFileWriter::Create(const std::string& final_path) {
  if (file_ >= 0 || !tmp_path_.empty()) {
    return Status::FailedPrecondition("result file already created");
  }
  if (final_path.empty()) return Status::InvalidArgument("result file path is empty");
  Hdf5Lock lock;
  hid_t fapl_id = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl_id < 0) return H5Error("create file access list");
  Hid fapl(fapl_id, H5Pclose);
  if (H5Pset_libver_bounds(fapl_id, H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0) {
    return H5Error("set format version bounds");
  }
  // SEMI: H5Fclose fails if an object is still open instead of quietly deferring the
  // close, so Commit() never fsyncs and renames a file HDF5 has not finished writing.
  if (H5Pset_fclose_degree(fapl_id, H5F_CLOSE_SEMI) < 0) return H5Error("set close degree");
  const std::string tmp = final_path + ".tmp";
  tmp_path_ = tmp;  // even a failed create may leave a file behind for the destructor
  final_path_ = final_path;
  hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl_id);
  if (f < 0) return H5Error("create " + tmp);
  file_ = f;
  return Status::Ok();
}

Status ResultFileWriter::SetStringAttribute(const std::string& group, const std::string& name,
                                            const std::string& value) {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open for writing");
  if (name.empty()) return Status::InvalidArgument("attribute name is empty");
  Hdf5Lock lock;
  Hid obj;
  // An existing dataset may carry attributes too; anything missing is created as groups.
  Status s = PathExists(file_, group) ? OpenObject(file_, group, &obj, nullptr)
                                      : EnsureGroup(file_, group, &obj);
  if (!s.ok()) return s;
  return WriteStringAttr(obj.get(), name, value, group + "@" + name);
}

Status ResultFileWriter::SetNumberAttribute(const std::string& group, const std::string& name,
                                            double value) {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open for writing");
  if (name.empty()) return Status::InvalidArgument("attribute name is empty");
  Hdf5Lock lock;
  Hid obj;
  Status s = PathExists(file_, group) ? OpenObject(file_, group, &obj, nullptr)
                                      : EnsureGroup(file_, group, &obj);
  if (!s.ok()) return s;
  return WriteScalarAttr(obj.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value,
                         group + "@" + name);
}

Status ResultFileWriter::WriteText(const std::string& dataset_path, const std::string& text) {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open for writing");
  if (Status s = CheckNoNul(text, "dataset " + dataset_path); !s.ok()) return s;
  std::string parent, leaf;
  if (Status s = SplitLeaf(dataset_path, &parent, &leaf); !s.ok()) return s;
  Hdf5Lock lock;
  if (PathExists(file_, dataset_path)) {
    return Status::AlreadyExists("'" + dataset_path + "' exists");
  }
  Hid group, type, space;
  if (Status s = EnsureGroup(file_, parent, &group); !s.ok()) return s;
  if (Status s = Utf8StringType(&type); !s.ok()) return s;
  if (Status s = ScalarSpace(&space); !s.ok()) return s;
  hid_t d = H5Dcreate2(group.get(), leaf.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                       H5P_DEFAULT);
  if (d < 0) return H5Error("create dataset " + dataset_path);
  Hid ds(d, H5Dclose);
  const char* p = text.c_str();
  if (H5Dwrite(d, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0) {
    return H5Error("write dataset " + dataset_path);
  }
  return Status::Ok();
}

Status ResultFileWriter::WriteTable(const std::string& group, const Table& table) {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open for writing");
  // Validate everything before touching the file, so a bad table leaves nothing behind.
  const size_t rows = table.rows();
  std::set<std::string> seen;
  std::string columns;
  auto check = [&](const std::string& name, size_t n) -> Status {
    if (!ValidName(name)) {
      return Status::InvalidArgument("table " + group + ": column name '" + name +
                                     "' must match [a-z0-9_]+");
    }
    if (!seen.insert(name).second) {
      return Status::InvalidArgument("table " + group + ": duplicate column '" + name + "'");
    }
    if (n != rows) {
      return Status::InvalidArgument("table " + group + ": column '" + name + "' has " +
                                     std::to_string(n) + " rows, expected " + std::to_string(rows));
    }
    if (!columns.empty()) columns += ',';
    columns += name;
    return Status::Ok();
  };
  for (const NumericColumn& c : table.numeric) {
    if (Status s = check(c.name, c.values.size()); !s.ok()) return s;
  }
  for (const TextColumn& c : table.text) {
    if (Status s = check(c.name, c.values.size()); !s.ok()) return s;
    for (const std::string& v : c.values) {
      if (Status s = CheckNoNul(v, "table " + group + " column " + c.name); !s.ok()) return s;
    }
  }
  Hdf5Lock lock;
  Hid g;
  if (Status s = EnsureGroup(file_, group, &g); !s.ok()) return s;
  // One table per group: a second one would orphan the first one's columns.
  const htri_t is_table = H5Aexists(g.get(), "columns");
  if (is_table < 0) return H5Error("look up " + group + "@columns");
  if (is_table > 0) return Status::AlreadyExists("'" + group + "' already holds a table");
  for (const std::string& name : seen) {
    const htri_t exists = H5Lexists(g.get(), name.c_str(), H5P_DEFAULT);
    if (exists < 0) return H5Error("look up " + group + "/" + name);
    if (exists > 0) return Status::AlreadyExists("table " + group + ": '" + name + "' exists");
  }
  const std::string prefix = group == "/" ? "/" : group + "/";

  for (const NumericColumn& c : table.numeric) {
    const std::string where = prefix + c.name;
    Hid ds;
    if (Status s = Create1D(g.get(), c.name, H5T_IEEE_F64LE, rows, where, &ds); !s.ok()) return s;
    // Nothing to write for 0 rows, and HDF5 rejects a null buffer even then.
    if (rows > 0 &&
        H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) < 0) {
      return H5Error("write dataset " + where);
    }
    if (Status s = WriteStringAttr(ds.get(), "units", c.units, where + "@units"); !s.ok()) return s;
    if (Status s = WriteStringAttr(ds.get(), "description", c.description, where + "@description");
        !s.ok()) {
      return s;
    }
  }
  Hid str_type;
  if (Status s = Utf8StringType(&str_type); !s.ok()) return s;
  for (const TextColumn& c : table.text) {
    const std::string where = prefix + c.name;
    Hid ds;
    if (Status s = Create1D(g.get(), c.name, str_type.get(), rows, where, &ds); !s.ok()) return s;
    std::vector<const char*> ptrs;
    ptrs.reserve(rows);
    for (const std::string& v : c.values) ptrs.push_back(v.c_str());
    if (rows > 0 &&
        H5Dwrite(ds.get(), str_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
      return H5Error("write dataset " + where);
    }
    if (Status s = WriteStringAttr(ds.get(), "description", c.description, where + "@description");
        !s.ok()) {
      return s;
    }
  }
  const int64_t nrows = static_cast<int64_t>(rows);
  if (Status s = WriteScalarAttr(g.get(), "rows", H5T_STD_I64LE, H5T_NATIVE_INT64, &nrows,
                                 group + "@rows");
      !s.ok()) {
    return s;
  }
  return WriteStringAttr(g.get(), "columns", columns, group + "@columns");
}

Status ResultFileWriter::Commit() {
  if (committed_) return Status::FailedPrecondition("result file already committed");
  if (file_ < 0) return Status::FailedPrecondition("result file is not open for writing");
  {
    Hdf5Lock lock;
    if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) return H5Error("flush " + tmp_path_);
    if (H5Fclose(file_) < 0) return H5Error("close " + tmp_path_);
    file_ = -1;
  }
  // H5Fflush only hands the data to the kernel; fsync makes it durable before the rename
  // publishes it, and the directory fsync makes the rename itself durable.
  if (Status s = FsyncPath(tmp_path_, O_RDONLY); !s.ok()) return s;
  if (::rename(tmp_path_.c_str(), final_path_.c_str()) != 0) {
    return ErrnoError("rename " + tmp_path_ + " to " + final_path_);
  }
  committed_ = true;
  std::string dir = std::filesystem::path(final_path_).parent_path().string();
  if (dir.empty()) dir = ".";
  return FsyncPath(dir, O_RDONLY | O_DIRECTORY);
}

// ---------------------------------------------------------------------------------------
// Reader

ResultFileReader::~ResultFileReader() {
  if (file_ >= 0) {
    Hdf5Lock lock;
    H5Fclose(file_);
  }
}

Status ResultFileReader::Open(const std::string& path) {
  if (file_ >= 0) return Status::FailedPrecondition("result file reader already open");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return Status::NotFound("no result file " + path);
    return ErrnoError("stat " + path);
  }
  if (!S_ISREG(st.st_mode)) return Status::InvalidArgument(path + " is not a regular file");
  Hdf5Lock lock;
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) return H5Error("probe " + path);
  if (is_hdf5 == 0) return Status::Corruption(path + " is not an HDF5 file");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    // The signature is there but the file cannot be opened: typically truncated.
    Status s = H5Error("open " + path);
    return Status::Corruption(s.message());
  }
  file_ = f;
  return Status::Ok();
}

Status ResultFileReader::ReadStringAttribute(const std::string& group, const std::string& name,
                                             std::string* out) const {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open");
  Hdf5Lock lock;
  Hid obj;
  if (Status s = OpenObject(file_, group, &obj, nullptr); !s.ok()) return s;
  return ReadStringAttr(obj.get(), name, group + "@" + name, out);
}

Status ResultFileReader::ReadNumberAttribute(const std::string& group, const std::string& name,
                                             double* out) const {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open");
  Hdf5Lock lock;
  Hid obj;
  if (Status s = OpenObject(file_, group, &obj, nullptr); !s.ok()) return s;
  return ReadNumberAttr(obj.get(), name, group + "@" + name, out);
}

Status ResultFileReader::ReadText(const std::string& dataset_path, std::string* out) const {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open");
  Hdf5Lock lock;
  Hid obj;
  H5O_type_t type;
  if (Status s = OpenObject(file_, dataset_path, &obj, &type); !s.ok()) return s;
  if (type != H5O_TYPE_DATASET) {
    return Status::InvalidArgument("'" + dataset_path + "' is not a dataset");
  }
  const hid_t d = obj.get();
  Hid dtype(H5Dget_type(d), H5Tclose);
  Hid space(H5Dget_space(d), H5Sclose);
  if (!dtype.ok() || !space.ok()) return H5Error("inspect dataset " + dataset_path);
  return ReadOneString(
      dtype.get(), space.get(),
      [d](hid_t t, void* buf) { return H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
      "dataset " + dataset_path, out);
}

Status ResultFileReader::ReadTable(const std::string& group, Table* out) const {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open");
  out->numeric.clear();
  out->text.clear();
  Hdf5Lock lock;
  Hid g;
  if (Status s = OpenGroup(file_, group, &g); !s.ok()) return s;
  std::string column_list;
  Status s = ReadStringAttr(g.get(), "columns", group + "@columns", &column_list);
  if (s.code() == Status::Code::kNotFound) {
    return Status::NotFound("'" + group + "' is not a table (no 'columns' attribute)");
  }
  if (!s.ok()) return s;
  double stored_rows = -1;
  if (s = ReadNumberAttr(g.get(), "rows", group + "@rows", &stored_rows);
      !s.ok() && s.code() != Status::Code::kNotFound) {
    return s;
  }
  const std::string prefix = group == "/" ? "/" : group + "/";
  for (const std::string& name : SplitColumns(column_list)) {
    const std::string where = prefix + name;
    if (!ValidName(name)) {
      return Status::Corruption(group + "@columns lists bad name '" + name + "'");
    }
    const htri_t exists = H5Lexists(g.get(), name.c_str(), H5P_DEFAULT);
    if (exists < 0) return H5Error("look up " + where);
    if (exists == 0) return Status::Corruption("table column " + where + " is missing");
    hid_t d = H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT);
    if (d < 0) return H5Error("open dataset " + where);
    Hid ds(d, H5Dclose);
    Hid dtype(H5Dget_type(d), H5Tclose);
    Hid space(H5Dget_space(d), H5Sclose);
    if (!dtype.ok() || !space.ok()) return H5Error("inspect dataset " + where);
    if (H5Sget_simple_extent_ndims(space.get()) != 1) {
      return Status::Corruption("table column " + where + " is not 1-D");
    }
    hsize_t dims[1] = {0};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const size_t n = static_cast<size_t>(dims[0]);
    if (stored_rows >= 0 && static_cast<double>(n) != stored_rows) {
      return Status::Corruption("table column " + where + " has " + std::to_string(n) +
                                " rows, table says " +
                                std::to_string(static_cast<int64_t>(stored_rows)));
    }
    const H5T_class_t cls = H5Tget_class(dtype.get());
    if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
      NumericColumn& c = out->numeric.emplace_back();
      c.name = name;
      c.values.resize(n);
      if (n > 0 &&
          H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) < 0) {
        return H5Error("read dataset " + where);
      }
      if (s = ReadOptionalStringAttr(d, "units", where + "@units", &c.units); !s.ok()) return s;
      if (s = ReadOptionalStringAttr(d, "description", where + "@description", &c.description);
          !s.ok()) {
        return s;
      }
    } else if (cls == H5T_STRING) {
      TextColumn& c = out->text.emplace_back();
      c.name = name;
      c.values.reserve(n);
      const htri_t is_vlen = H5Tis_variable_str(dtype.get());
      if (is_vlen < 0) return H5Error("inspect dataset " + where);
      if (is_vlen > 0) {
        std::vector<char*> ptrs(n, nullptr);
        if (n > 0 && H5Dread(d, dtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
          return H5Error("read dataset " + where);
        }
        for (char* p : ptrs) c.values.emplace_back(p != nullptr ? p : "");
        if (n > 0) H5Dvlen_reclaim(dtype.get(), space.get(), H5P_DEFAULT, ptrs.data());
      } else {
        const size_t width = H5Tget_size(dtype.get());
        std::string buf(n * width, '\0');
        if (n > 0 && H5Dread(d, dtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
          return H5Error("read dataset " + where);
        }
        for (size_t i = 0; i < n; ++i) {
          std::string v = buf.substr(i * width, width);
          v.resize(std::min(v.find('\0'), v.size()));
          c.values.push_back(std::move(v));
        }
      }
      if (s = ReadOptionalStringAttr(d, "description", where + "@description", &c.description);
          !s.ok()) {
        return s;
      }
    } else {
      return Status::Corruption("table column " + where + " is neither numeric nor text");
    }
  }
  return Status::Ok();
}

Status ResultFileReader::ListGroups(const std::string& group, std::vector<std::string>* out) const {
  if (file_ < 0) return Status::FailedPrecondition("result file is not open");
  out->clear();
  Hdf5Lock lock;
  Hid g;
  if (Status s = OpenGroup(file_, group, &g); !s.ok()) return s;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, CollectGroup, out) < 0) {
    return H5Error("list " + group);
  }
  std::sort(out->begin(), out->end());
  return Status::Ok();
}

bool ResultFileReader::Exists(const std::string& path) const {
  if (file_ < 0) return false;
  Hdf5Lock lock;
  return PathExists(file_, path);
}

}  // namespace sorter::storage
