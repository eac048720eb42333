// The nozzle log through the HDF5 C API; every block of HDF5 calls holds the process-wide
// Hdf5Lock (hdf5_handle.h). Columns map onto NozzleLogRow fields by protobuf reflection,
// as the other result tables do (result_tables.cc), so a field added to the message
// becomes a column without code here.
#include "storage/nozzle_log_file.h"

#include <fcntl.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "storage/hdf5_handle.h"
#include "storage/hdf5_io.h"

namespace sorter::storage {
namespace {

namespace pb = google::protobuf;


// A column: the field it holds and its types in the file and in memory.
struct Column {
  const pb::FieldDescriptor* field;
  hid_t file_type;
  hid_t mem_type;
  size_t size;
};

// Every scalar field of NozzleLogRow, in declaration order. Called under the lock
// (H5T_NATIVE_* initialise the library on first use).
Status Columns(std::vector<Column>* out) {
  out->clear();
  const pb::Descriptor* d = v1::NozzleLogRow::descriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) return Status::Internal("NozzleLogRow." + f->name() + ": repeated fields are not columns");
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32: out->push_back({f, H5T_STD_I32LE, H5T_NATIVE_INT32, 4}); break;
      case pb::FieldDescriptor::CPPTYPE_UINT32: out->push_back({f, H5T_STD_U32LE, H5T_NATIVE_UINT32, 4}); break;
      case pb::FieldDescriptor::CPPTYPE_INT64: out->push_back({f, H5T_STD_I64LE, H5T_NATIVE_INT64, 8}); break;
      case pb::FieldDescriptor::CPPTYPE_UINT64: out->push_back({f, H5T_STD_U64LE, H5T_NATIVE_UINT64, 8}); break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: out->push_back({f, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8}); break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT: out->push_back({f, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, 4}); break;
      case pb::FieldDescriptor::CPPTYPE_BOOL: out->push_back({f, H5T_STD_U8LE, H5T_NATIVE_UINT8, 1}); break;
      default: return Status::Internal("NozzleLogRow." + f->name() + ": no column type for this field type");
    }
  }
  return Status::Ok();
}

// Times are seconds; ids, counts and flags are dimensionless.
const char* UnitsOf(const std::string& field) {
  return field == "issued_at" || field.find("_start") != std::string::npos || field.find("_end") != std::string::npos
             ? "s"
             : "1";
}

// `n` values of `c` from rows [first, first + n) of `rows` into a packed buffer.
void Pack(const Column& c, const NozzleLogRows& rows, int first, int n, std::vector<unsigned char>* buf) {
  buf->resize(static_cast<size_t>(n) * c.size);
  const pb::Reflection* r = v1::NozzleLogRow::GetReflection();
  unsigned char* p = buf->data();
  for (int i = 0; i < n; ++i, p += c.size) {
    const v1::NozzleLogRow& row = rows.Get(first + i);
    switch (c.field->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32: { const int32_t v = r->GetInt32(row, c.field); std::memcpy(p, &v, 4); break; }
      case pb::FieldDescriptor::CPPTYPE_UINT32: { const uint32_t v = r->GetUInt32(row, c.field); std::memcpy(p, &v, 4); break; }
      case pb::FieldDescriptor::CPPTYPE_INT64: { const int64_t v = r->GetInt64(row, c.field); std::memcpy(p, &v, 8); break; }
      case pb::FieldDescriptor::CPPTYPE_UINT64: { const uint64_t v = r->GetUInt64(row, c.field); std::memcpy(p, &v, 8); break; }
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: { const double v = r->GetDouble(row, c.field); std::memcpy(p, &v, 8); break; }
      case pb::FieldDescriptor::CPPTYPE_FLOAT: { const float v = r->GetFloat(row, c.field); std::memcpy(p, &v, 4); break; }
      case pb::FieldDescriptor::CPPTYPE_BOOL: *p = r->GetBool(row, c.field) ? 1 : 0; break;
      default: break;
    }
  }
}

// The value at `p` (packed as `c`) into field c.field of `row`.
void Unpack(const Column& c, const unsigned char* p, v1::NozzleLogRow* row) {
  const pb::Reflection* r = v1::NozzleLogRow::GetReflection();
  switch (c.field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32: { int32_t v; std::memcpy(&v, p, 4); r->SetInt32(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_UINT32: { uint32_t v; std::memcpy(&v, p, 4); r->SetUInt32(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_INT64: { int64_t v; std::memcpy(&v, p, 8); r->SetInt64(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_UINT64: { uint64_t v; std::memcpy(&v, p, 8); r->SetUInt64(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); r->SetDouble(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: { float v; std::memcpy(&v, p, 4); r->SetFloat(row, c.field, v); break; }
    case pb::FieldDescriptor::CPPTYPE_BOOL: r->SetBool(row, c.field, *p != 0); break;
    default: break;
  }
}

// A 1-D int64 attribute (an empty one is stored with one zero-length dimension).
Status WriteInt64ArrayAttr(hid_t obj, const char* name, const std::vector<int64_t>& values) {
  const hsize_t dims[1] = {values.size()};
  Hid space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Hid attr(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return H5Error(std::string("create attribute ") + name);
  if (!values.empty() && H5Awrite(attr.get(), H5T_NATIVE_INT64, values.data()) < 0) {
    return H5Error(std::string("write attribute ") + name);
  }
  return Status::Ok();
}

Status WriteInt64Attr(hid_t obj, const char* name, int64_t value) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
    return H5Error(std::string("write attribute ") + name);
  }
  return Status::Ok();
}

void CloseAll(int64_t* file, std::vector<int64_t>* columns) {
  for (int64_t& d : *columns) {
    if (d >= 0) H5Dclose(d);
  }
  columns->clear();
  if (*file >= 0) H5Fclose(*file);
  *file = -1;
}

// Reads rows [first, first + n) of one column into a packed buffer.
Status ReadSlab(hid_t dataset, const Column& c, int64_t first, int64_t n, std::vector<unsigned char>* buf) {
  buf->resize(static_cast<size_t>(n) * c.size);
  if (n == 0) return Status::Ok();
  Hid file_space(H5Dget_space(dataset), H5Sclose);
  const hsize_t start[1] = {static_cast<hsize_t>(first)}, count[1] = {static_cast<hsize_t>(n)};
  if (!file_space.ok() || H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0) {
    return H5Error("select rows of " + c.field->name());
  }
  Hid mem_space(H5Screate_simple(1, count, nullptr), H5Sclose);
  if (H5Dread(dataset, c.mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, buf->data()) < 0) {
    return H5Error("read " + std::string(kNozzleLogGroup) + "/" + c.field->name());
  }
  return Status::Ok();
}

}  // namespace

NozzleLogWriter::~NozzleLogWriter() {
  Hdf5Lock lock;
  CloseAll(&file_, &columns_);
}

Status NozzleLogWriter::Open(const std::string& staged_result, int nozzle_count) {
  if (file_ >= 0) return Status::FailedPrecondition("nozzle log already open");
  if (nozzle_count < 1) return Status::InvalidArgument("nozzle_count must be >= 1");
  Hdf5Lock lock;
  std::vector<Column> columns;
  if (Status s = Columns(&columns); !s.ok()) return s;
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // SEMI: closing fails while something is open, rather than deferring the close past the
  // rename in Publish().
  if (!fapl.ok() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0) return H5Error("file access list");
  const hid_t f = H5Fopen(staged_result.c_str(), H5F_ACC_RDWR, fapl.get());
  if (f < 0) return H5Error("open " + staged_result + " for writing");
  file_ = f;
  path_ = staged_result;

  Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if (!lcpl.ok() || H5Pset_create_intermediate_group(lcpl.get(), 1) < 0) return H5Error("link creation list");
  Hid group(H5Gcreate2(f, kNozzleLogGroup, lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return H5Error(std::string("create ") + kNozzleLogGroup);

  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  const hsize_t chunk[1] = {kNozzleLogChunkRows};
  if (!dcpl.ok() || H5Pset_chunk(dcpl.get(), 1, chunk) < 0) return H5Error("chunked layout");
  // Flags and nozzle ids compress to almost nothing; deflate is in every Debian build, but
  // the file stays readable without it when a build lacks the filter.
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    if (H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), 1) < 0) return H5Error("deflate filter");
  }
  const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED};
  Hid space(H5Screate_simple(1, dims, maxdims), H5Sclose);
  if (!space.ok()) return H5Error("extendible dataspace");
  std::string names;
  for (const Column& c : columns) {
    const hid_t d = H5Dcreate2(group.get(), c.field->name().c_str(), c.file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                               H5P_DEFAULT);
    if (d < 0) return H5Error("create " + std::string(kNozzleLogGroup) + "/" + c.field->name());
    columns_.push_back(d);
    if (Status s = WriteStringAttribute(d, "units", UnitsOf(c.field->name())); !s.ok()) return s;
    if (Status s = WriteStringAttribute(d, "description", ""); !s.ok()) return s;
    names += (names.empty() ? "" : ",") + c.field->name();
  }
  per_nozzle_.assign(static_cast<size_t>(nozzle_count), 0);
  rows_ = 0;
  return WriteStringAttribute(group.get(), "columns", names);
}

Status NozzleLogWriter::Append(const NozzleLogRows& block) {
  if (file_ < 0) return Status::FailedPrecondition("nozzle log is not open");
  const int n = block.size();
  for (int i = 0; i < n; ++i) {
    const int nozzle = block.Get(i).nozzle();
    if (nozzle < 0 || nozzle >= static_cast<int>(per_nozzle_.size())) {
      return Status::InvalidArgument("nozzle log row " + std::to_string(rows_ + i) + ": nozzle " +
                                     std::to_string(nozzle) + " outside [0, " + std::to_string(per_nozzle_.size()) +
                                     ")");
    }
  }
  if (n == 0) return Status::Ok();
  Hdf5Lock lock;
  std::vector<Column> columns;
  if (Status s = Columns(&columns); !s.ok()) return s;
  std::vector<unsigned char> buf;
  const hsize_t size[1] = {static_cast<hsize_t>(rows_ + n)};
  const hsize_t start[1] = {static_cast<hsize_t>(rows_)}, count[1] = {static_cast<hsize_t>(n)};
  Hid mem_space(H5Screate_simple(1, count, nullptr), H5Sclose);
  for (size_t k = 0; k < columns.size(); ++k) {
    const hid_t d = columns_[k];
    if (H5Dset_extent(d, size) < 0) return H5Error("extend " + columns[k].field->name());
    Hid file_space(H5Dget_space(d), H5Sclose);
    if (!file_space.ok() || H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0) {
      return H5Error("select new rows of " + columns[k].field->name());
    }
    Pack(columns[k], block, 0, n, &buf);
    if (H5Dwrite(d, columns[k].mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, buf.data()) < 0) {
      return H5Error("append to " + columns[k].field->name());
    }
  }
  for (int i = 0; i < n; ++i) ++per_nozzle_[static_cast<size_t>(block.Get(i).nozzle())];
  rows_ += n;
  return Status::Ok();
}

Status NozzleLogWriter::Publish(const std::string& final_path) {
  if (file_ < 0) return Status::FailedPrecondition("nozzle log is not open");
  {
    Hdf5Lock lock;
    Hid group(H5Gopen2(file_, kNozzleLogGroup, H5P_DEFAULT), H5Gclose);
    if (!group.ok()) return H5Error(std::string("open ") + kNozzleLogGroup);
    if (Status s = WriteInt64ArrayAttr(group.get(), "rows_per_nozzle", per_nozzle_); !s.ok()) return s;
    if (Status s = WriteInt64Attr(group.get(), "rows", rows_); !s.ok()) return s;
    group.Reset();
    for (int64_t& d : columns_) {
      if (H5Dclose(d) < 0) return H5Error("close a nozzle log column");
      d = -1;
    }
    columns_.clear();
    const herr_t flushed = H5Fflush(file_, H5F_SCOPE_GLOBAL);
    const herr_t closed = H5Fclose(file_);
    file_ = -1;
    if (flushed < 0 || closed < 0) return H5Error("close " + path_);
  }
  return PublishFile(path_, final_path);
}

NozzleLogReader::~NozzleLogReader() {
  Hdf5Lock lock;
  CloseAll(&file_, &columns_);
}

Status NozzleLogReader::Open(const std::string& result_path) {
  if (file_ >= 0) return Status::FailedPrecondition("nozzle log already open");
  Hdf5Lock lock;
  std::vector<Column> columns;
  if (Status s = Columns(&columns); !s.ok()) return s;
  const hid_t f = H5Fopen(result_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return H5Error("open " + result_path);
  file_ = f;
  if (H5Lexists(f, "/sorting", H5P_DEFAULT) <= 0 || H5Lexists(f, kNozzleLogGroup, H5P_DEFAULT) <= 0) {
    return Status::NotFound(result_path + " has no nozzle log");
  }
  Hid group(H5Gopen2(f, kNozzleLogGroup, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) return H5Error(std::string("open ") + kNozzleLogGroup);
  rows_ = -1;
  for (const Column& c : columns) {
    // A column this build knows but an older file lacks stays at the field's default.
    if (H5Lexists(group.get(), c.field->name().c_str(), H5P_DEFAULT) <= 0) {
      if (c.field->name() == "nozzle") return Status::Corruption(result_path + ": the nozzle log has no nozzle column");
      columns_.push_back(-1);
      continue;
    }
    const hid_t d = H5Dopen2(group.get(), c.field->name().c_str(), H5P_DEFAULT);
    if (d < 0) return H5Error("open " + std::string(kNozzleLogGroup) + "/" + c.field->name());
    columns_.push_back(d);
    Hid space(H5Dget_space(d), H5Sclose);
    hsize_t n = 0;
    if (!space.ok() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &n, nullptr) < 0) {
      return Status::Corruption(result_path + ": nozzle log column " + c.field->name() + " is not 1-D");
    }
    if (rows_ >= 0 && static_cast<int64_t>(n) != rows_) {
      return Status::Corruption(result_path + ": nozzle log columns differ in length");
    }
    rows_ = static_cast<int64_t>(n);
  }
  if (H5Aexists(group.get(), "rows_per_nozzle") > 0) {
    Hid attr(H5Aopen(group.get(), "rows_per_nozzle", H5P_DEFAULT), H5Aclose);
    Hid space(H5Aget_space(attr.get()), H5Sclose);
    const hssize_t n = space.ok() ? H5Sget_simple_extent_npoints(space.get()) : -1;
    if (n < 0) return H5Error("read rows_per_nozzle");
    per_nozzle_.assign(static_cast<size_t>(n), 0);
    if (n > 0 && H5Aread(attr.get(), H5T_NATIVE_INT64, per_nozzle_.data()) < 0) return H5Error("read rows_per_nozzle");
  }
  return Status::Ok();
}

int64_t NozzleLogReader::RowsOfNozzle(int nozzle) const {
  if (nozzle < 0 || nozzle >= static_cast<int>(per_nozzle_.size())) return 0;
  return per_nozzle_[static_cast<size_t>(nozzle)];
}

Status NozzleLogReader::Read(int64_t start, int max_rows, int nozzle, NozzleLogRows* out, int64_t* next) const {
  if (file_ < 0) return Status::FailedPrecondition("nozzle log is not open");
  if (start < 0 || start > rows_) {
    return Status::InvalidArgument("row " + std::to_string(start) + " outside [0, " + std::to_string(rows_) + "]");
  }
  Hdf5Lock lock;
  std::vector<Column> columns;
  if (Status s = Columns(&columns); !s.ok()) return s;
  size_t nozzle_column = 0;
  while (columns[nozzle_column].field->name() != "nozzle") ++nozzle_column;

  // Rows [first, first + n) of every column; `take` says which of them to return.
  std::vector<std::vector<unsigned char>> bufs(columns.size());
  auto emit = [&](int64_t first, int64_t n, const std::vector<int64_t>& take) -> Status {
    for (size_t k = 0; k < columns.size(); ++k) {
      if (columns_[k] < 0) continue;
      if (Status s = ReadSlab(columns_[k], columns[k], first, n, &bufs[k]); !s.ok()) return s;
    }
    for (int64_t i : take) {
      v1::NozzleLogRow* row = out->Add();
      for (size_t k = 0; k < columns.size(); ++k) {
        if (columns_[k] >= 0) Unpack(columns[k], bufs[k].data() + static_cast<size_t>(i - first) * columns[k].size, row);
      }
    }
    return Status::Ok();
  };

  *next = start;
  if (max_rows <= 0) return Status::Ok();
  if (nozzle < 0) {
    const int64_t n = std::min<int64_t>(max_rows, rows_ - start);
    std::vector<int64_t> take(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) take[static_cast<size_t>(i)] = start + i;
    if (Status s = emit(start, n, take); !s.ok()) return s;
    *next = start + n;
    return Status::Ok();
  }
  // A filter scans the nozzle column a chunk at a time and reads the other columns only
  // over the span of the rows it keeps.
  int64_t wanted = max_rows;
  std::vector<unsigned char> ids;
  for (int64_t pos = start; pos < rows_;) {
    const int64_t n = std::min<int64_t>(static_cast<int64_t>(kNozzleLogChunkRows), rows_ - pos);
    if (Status s = ReadSlab(columns_[nozzle_column], columns[nozzle_column], pos, n, &ids); !s.ok()) return s;
    std::vector<int64_t> take;
    for (int64_t i = 0; i < n && static_cast<int64_t>(take.size()) < wanted; ++i) {
      int32_t id;
      std::memcpy(&id, ids.data() + static_cast<size_t>(i) * 4, 4);
      if (id == nozzle) take.push_back(pos + i);
    }
    if (!take.empty()) {
      if (Status s = emit(take.front(), take.back() - take.front() + 1, take); !s.ok()) return s;
      wanted -= static_cast<int64_t>(take.size());
    }
    if (wanted == 0) {
      *next = take.back() + 1;
      return Status::Ok();
    }
    pos += n;
  }
  *next = rows_;
  return Status::Ok();
}

}  // namespace sorter::storage
