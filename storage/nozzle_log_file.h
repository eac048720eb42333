// The nozzle log of a sorting result file (storage/FORMAT.md "Sorting results"): one row
// per nozzle command (sorter.v1.NozzleLogRow), which can be millions of rows, so it is
// never one proto message. It is written in blocks into a result file that
// WriteResultFile has already written under a staging name, and read back in pages.
//
// Layout: the group /sorting/nozzle_log is a table like the others (a "columns" attribute,
// one 1-D dataset per NozzleLogRow field, named as the field), but each column is chunked
// (kNozzleLogChunkRows rows per chunk) with an unlimited maximum size, so that blocks are
// appended without knowing the total, and stored in the field's own type (int32, uint32,
// float64, and uint8 for bools) rather than float64: a million rows take 51 MB, not 80.
//
// Write order (crash safety): WriteResultFile writes and renames "<final>.staged"; the
// writer opens it, appends, and Publish() flushes, fsyncs and renames it to <final>. A
// crash leaves a stray .staged file and never a final file without its log.
#pragma once

#include <google/protobuf/repeated_ptr_field.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sorter/v1/sorting.pb.h"
#include "storage/status.h"

namespace sorter::storage {

inline constexpr char kNozzleLogGroup[] = "/sorting/nozzle_log";
// Rows per HDF5 chunk: 16384 rows are 128 KiB of a float64 column, inside HDF5's default
// 1 MiB chunk cache, and a page of ListActivations (at most 10000 rows) touches one or two
// chunks per column.
inline constexpr size_t kNozzleLogChunkRows = 16384;

using NozzleLogRows = google::protobuf::RepeatedPtrField<v1::NozzleLogRow>;

class NozzleLogWriter {
 public:
  NozzleLogWriter() = default;
  ~NozzleLogWriter();  // closes an unpublished file and leaves it where it is
  NozzleLogWriter(const NozzleLogWriter&) = delete;
  NozzleLogWriter& operator=(const NozzleLogWriter&) = delete;

  // Opens `staged_result` (a complete result file) read-write and creates the empty
  // columns. `nozzle_count` sizes the per-nozzle row counts (rows_per_nozzle); a row whose
  // nozzle is outside [0, nozzle_count) is refused by Append.
  Status Open(const std::string& staged_result, int nozzle_count);
  // Appends one block (any size, 0 included).
  Status Append(const NozzleLogRows& block);
  // Writes the row counts, closes the file, fsyncs it and renames it to `final_path`.
  Status Publish(const std::string& final_path);
  int64_t rows() const { return rows_; }

 private:
  int64_t file_ = -1;  // hid_t, kept opaque so callers need no HDF5 headers
  std::vector<int64_t> columns_;  // one dataset id per column, in field order
  std::string path_;
  int64_t rows_ = 0;
  std::vector<int64_t> per_nozzle_;
};

class NozzleLogReader {
 public:
  NozzleLogReader() = default;
  ~NozzleLogReader();
  NozzleLogReader(const NozzleLogReader&) = delete;
  NozzleLogReader& operator=(const NozzleLogReader&) = delete;

  // NotFound when the file has no nozzle log (not a sorting result), IoError when it does
  // not open, Corruption when the columns disagree.
  Status Open(const std::string& result_path);
  int64_t rows() const { return rows_; }
  // Rows of one nozzle (0 for a nozzle the bar does not have).
  int64_t RowsOfNozzle(int nozzle) const;

  // Appends to *out up to `max_rows` rows with index >= `start` whose nozzle is `nozzle`
  // (every row when nozzle < 0), in file order. *next is the index to continue from: after
  // the last row returned, or rows() when the end was reached.
  Status Read(int64_t start, int max_rows, int nozzle, NozzleLogRows* out, int64_t* next) const;

 private:
  int64_t file_ = -1;
  std::vector<int64_t> columns_;
  int64_t rows_ = 0;
  std::vector<int64_t> per_nozzle_;
};

}  // namespace sorter::storage
