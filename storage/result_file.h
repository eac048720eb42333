// Result files: one HDF5 file per job, laid out as documented in storage/FORMAT.md.
//
// The writer creates "<path>.tmp", and Commit() flushes, closes, fsyncs and renames it to
// <path>, so a reader never sees a half-written file under the final name and a crash
// leaves at most a stray .tmp. Tables are stored column-wise: one 1-D dataset per column
// under the table's group, each with "units" and "description" attributes, so that h5py
// and HDFView show names and units without a schema.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "storage/status.h"

namespace sorter::storage {

struct NumericColumn {
  std::string name;          // dataset name, [a-z0-9_]+
  std::string units;         // SI symbol ("m", "s", "m/s", "deg", "1" for dimensionless)
  std::string description;
  std::vector<double> values;
};

struct TextColumn {
  std::string name;
  std::string description;
  std::vector<std::string> values;
};

// All columns of one table have the same length (checked on write).
struct Table {
  std::vector<NumericColumn> numeric;
  std::vector<TextColumn> text;
  size_t rows() const;
  const NumericColumn* FindNumeric(const std::string& name) const;
  const TextColumn* FindText(const std::string& name) const;
};

class ResultFileWriter {
 public:
  ResultFileWriter() = default;
  ~ResultFileWriter();  // an uncommitted file is closed and its .tmp removed
  ResultFileWriter(const ResultFileWriter&) = delete;
  ResultFileWriter& operator=(const ResultFileWriter&) = delete;

  Status Create(const std::string& final_path);
  // Creates intermediate groups as needed. `group` is an absolute path such as "/provenance".
  Status SetStringAttribute(const std::string& group, const std::string& name, const std::string& value);
  Status SetNumberAttribute(const std::string& group, const std::string& name, double value);
  // A scalar variable-length UTF-8 string dataset (e.g. "/scenario" holding JSON).
  Status WriteText(const std::string& dataset_path, const std::string& text);
  Status WriteTable(const std::string& group, const Table& table);
  Status Commit();

 private:
  int64_t file_ = -1;  // hid_t, kept opaque so callers need no HDF5 headers
  std::string final_path_;
  std::string tmp_path_;
  bool committed_ = false;
};

class ResultFileReader {
 public:
  ResultFileReader() = default;
  ~ResultFileReader();
  ResultFileReader(const ResultFileReader&) = delete;
  ResultFileReader& operator=(const ResultFileReader&) = delete;

  Status Open(const std::string& path);
  Status ReadStringAttribute(const std::string& group, const std::string& name, std::string* out) const;
  Status ReadNumberAttribute(const std::string& group, const std::string& name, double* out) const;
  Status ReadText(const std::string& dataset_path, std::string* out) const;
  Status ReadTable(const std::string& group, Table* out) const;
  // Names of the direct child groups of `group`, sorted.
  Status ListGroups(const std::string& group, std::vector<std::string>* out) const;
  bool Exists(const std::string& path) const;

 private:
  int64_t file_ = -1;
};

}  // namespace sorter::storage
