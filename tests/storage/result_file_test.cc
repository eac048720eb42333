#include "storage/result_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "tests/storage/temp_dir.h"

namespace sorter::storage {
namespace {

using test_util::TempDir;
namespace fs = std::filesystem;

#define ASSERT_OK(expr)                                     \
  do {                                                      \
    const ::sorter::Status _s = (expr);                     \
    ASSERT_TRUE(_s.ok()) << #expr << ": " << _s.ToString(); \
  } while (0)

// Compares bit patterns, so NaN payloads and -0.0 count too.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Table SampleTable() {
  Table t;
  // Deliberately not in name order: reading back must keep this order.
  t.numeric.push_back(
      {"speed", "m/s", "belt speed", {1.3, 0.1, -0.0, 2.5e-310, 1e300, 3.0, -7.25}});
  t.numeric.push_back(
      {"angle",
       "deg",
       "nozzle angle, from vertical",
       {0.0, 1.0 / 3.0, 45.0, -90.0, std::numeric_limits<double>::max(),
        std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}});
  t.text.push_back(
      {"object", "object class", {"brick", "O.2", "", "µ-glass", "a,b", "line\nbreak", "日本"}});
  t.text.push_back({"comment", "", {"x", "y", "z", "", "", "", "last"}});
  return t;
}

void ExpectSameTable(const Table& got, const Table& want) {
  ASSERT_EQ(got.numeric.size(), want.numeric.size());
  ASSERT_EQ(got.text.size(), want.text.size());
  for (size_t i = 0; i < want.numeric.size(); ++i) {
    const NumericColumn& g = got.numeric[i];
    const NumericColumn& w = want.numeric[i];
    EXPECT_EQ(g.name, w.name);
    EXPECT_EQ(g.units, w.units);
    EXPECT_EQ(g.description, w.description);
    ASSERT_EQ(g.values.size(), w.values.size()) << w.name;
    for (size_t r = 0; r < w.values.size(); ++r) {
      if (std::isnan(w.values[r])) {
        EXPECT_TRUE(SameBits(g.values[r], w.values[r])) << w.name << "[" << r << "]";
      } else {
        EXPECT_EQ(g.values[r], w.values[r]) << w.name << "[" << r << "]";
        EXPECT_EQ(std::signbit(g.values[r]), std::signbit(w.values[r]))
            << w.name << "[" << r << "]";
      }
    }
  }
  for (size_t i = 0; i < want.text.size(); ++i) {
    EXPECT_EQ(got.text[i].name, want.text[i].name);
    EXPECT_EQ(got.text[i].description, want.text[i].description);
    EXPECT_EQ(got.text[i].values, want.text[i].values);
  }
  EXPECT_EQ(got.rows(), want.rows());
}

const char* kScenario = R"({"belt": {"speed_m_s": 1.3, "width_m": 0.6}, "name": "Prüfstand 2"})";

void WriteSampleFile(const std::string& path) {
  ResultFileWriter w;
  ASSERT_OK(w.Create(path));
  ASSERT_OK(w.SetStringAttribute("/", "format", "sorter-result"));
  ASSERT_OK(w.SetNumberAttribute("/", "format_version", 1));
  ASSERT_OK(w.SetStringAttribute("/", "job_id", "j0123456789abcdef"));
  ASSERT_OK(w.SetStringAttribute("/", "run_kind", "adjustment"));
  ASSERT_OK(w.WriteText("/scenario", kScenario));
  ASSERT_OK(w.SetStringAttribute("/provenance", "engine_version", "0.1.0"));
  ASSERT_OK(w.SetNumberAttribute("/provenance", "seed", 42));
  ASSERT_OK(w.SetNumberAttribute("/provenance", "wall_time_seconds", 0.1 + 0.2));
  ASSERT_OK(w.SetStringAttribute("/deep/nested/group", "note", "created on demand"));
  ASSERT_OK(w.WriteTable("/adjustment/points", SampleTable()));

  Table empty;
  empty.numeric.push_back({"x", "m", "position", {}});
  empty.text.push_back({"tag", "label", {}});
  ASSERT_OK(w.WriteTable("/adjustment/empty", empty));
  Table text_only;
  text_only.text.push_back({"name", "who", {"a", "b"}});
  ASSERT_OK(w.WriteTable("/adjustment/text_only", text_only));
  ASSERT_OK(w.WriteTable("/adjustment/no_columns", Table{}));
  ASSERT_OK(w.Commit());
}

TEST(ResultFileTest, RoundTripIsBitExact) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  WriteSampleFile(path);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  std::string s;
  double d = 0;
  ASSERT_OK(r.ReadStringAttribute("/", "format", &s));
  EXPECT_EQ(s, "sorter-result");
  ASSERT_OK(r.ReadNumberAttribute("/", "format_version", &d));
  EXPECT_EQ(d, 1.0);
  ASSERT_OK(r.ReadStringAttribute("/", "job_id", &s));
  EXPECT_EQ(s, "j0123456789abcdef");
  ASSERT_OK(r.ReadText("/scenario", &s));
  EXPECT_EQ(s, kScenario);
  ASSERT_OK(r.ReadStringAttribute("/provenance", "engine_version", &s));
  EXPECT_EQ(s, "0.1.0");
  ASSERT_OK(r.ReadNumberAttribute("/provenance", "wall_time_seconds", &d));
  EXPECT_EQ(d, 0.1 + 0.2);
  ASSERT_OK(r.ReadStringAttribute("/deep/nested/group", "note", &s));
  EXPECT_EQ(s, "created on demand");

  Table t;
  ASSERT_OK(r.ReadTable("/adjustment/points", &t));
  ExpectSameTable(t, SampleTable());
  ASSERT_NE(t.FindNumeric("angle"), nullptr);
  EXPECT_EQ(t.FindNumeric("angle")->units, "deg");
  ASSERT_NE(t.FindText("object"), nullptr);
  EXPECT_EQ(t.FindNumeric("nope"), nullptr);
  ASSERT_OK(r.ReadNumberAttribute("/adjustment/points", "rows", &d));
  EXPECT_EQ(d, 7.0);
  ASSERT_OK(r.ReadStringAttribute("/adjustment/points", "columns", &s));
  EXPECT_EQ(s, "speed,angle,object,comment");

  ASSERT_OK(r.ReadTable("/adjustment/empty", &t));
  ASSERT_EQ(t.numeric.size(), 1u);
  ASSERT_EQ(t.text.size(), 1u);
  EXPECT_EQ(t.numeric[0].name, "x");
  EXPECT_EQ(t.numeric[0].units, "m");
  EXPECT_TRUE(t.numeric[0].values.empty());
  EXPECT_EQ(t.text[0].name, "tag");
  EXPECT_TRUE(t.text[0].values.empty());
  EXPECT_EQ(t.rows(), 0u);

  ASSERT_OK(r.ReadTable("/adjustment/text_only", &t));
  EXPECT_TRUE(t.numeric.empty());
  ASSERT_EQ(t.text.size(), 1u);
  EXPECT_EQ(t.text[0].values, (std::vector<std::string>{"a", "b"}));

  ASSERT_OK(r.ReadTable("/adjustment/no_columns", &t));
  EXPECT_TRUE(t.numeric.empty());
  EXPECT_TRUE(t.text.empty());
}

TEST(ResultFileTest, ListGroupsAndExists) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  WriteSampleFile(path);
  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  std::vector<std::string> groups;
  ASSERT_OK(r.ListGroups("/", &groups));
  EXPECT_EQ(groups,
            (std::vector<std::string>{"adjustment", "deep", "provenance"}));  // no /scenario
  ASSERT_OK(r.ListGroups("/adjustment", &groups));
  EXPECT_EQ(groups, (std::vector<std::string>{"empty", "no_columns", "points", "text_only"}));
  ASSERT_OK(r.ListGroups("/adjustment/points", &groups));
  EXPECT_TRUE(groups.empty());  // only datasets there
  EXPECT_EQ(r.ListGroups("/missing", &groups).code(), Status::Code::kNotFound);

  EXPECT_TRUE(r.Exists("/"));
  EXPECT_TRUE(r.Exists("/scenario"));
  EXPECT_TRUE(r.Exists("/adjustment/points/speed"));
  EXPECT_TRUE(r.Exists("/deep/nested/group"));
  EXPECT_FALSE(r.Exists("/adjustment/points/nope"));
  EXPECT_FALSE(r.Exists("/nope/deeper/still"));
  EXPECT_FALSE(r.Exists("/scenario/child"));
  EXPECT_FALSE(r.Exists("relative"));
}

TEST(ResultFileTest, MissingObjectsAndWrongTypes) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  WriteSampleFile(path);
  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  std::string s;
  double d;
  Table t;
  EXPECT_EQ(r.ReadText("/nope", &s).code(), Status::Code::kNotFound);
  EXPECT_EQ(r.ReadStringAttribute("/", "nope", &s).code(), Status::Code::kNotFound);
  EXPECT_EQ(r.ReadStringAttribute("/nope", "format", &s).code(), Status::Code::kNotFound);
  EXPECT_EQ(r.ReadTable("/provenance", &t).code(), Status::Code::kNotFound);  // not a table
  EXPECT_EQ(r.ReadNumberAttribute("/", "format", &d).code(), Status::Code::kCorruption);
  EXPECT_EQ(r.ReadStringAttribute("/", "format_version", &s).code(), Status::Code::kCorruption);
}

// The layout is a contract with h5py/HDFView users, so check it with raw HDF5 calls rather
// than through the reader under test.
TEST(ResultFileTest, OnDiskLayoutIsPlainHdf5) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  WriteSampleFile(path);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);

  hid_t ds = H5Dopen2(f, "/adjustment/points/speed", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  hid_t type = H5Dget_type(ds);
  EXPECT_EQ(H5Tget_class(type), H5T_FLOAT);
  EXPECT_EQ(H5Tget_size(type), 8u);
  H5Tclose(type);
  hid_t space = H5Dget_space(ds);
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 1);
  EXPECT_EQ(H5Sget_simple_extent_npoints(space), 7);
  H5Sclose(space);
  EXPECT_GT(H5Aexists(ds, "units"), 0);
  EXPECT_GT(H5Aexists(ds, "description"), 0);
  H5Dclose(ds);

  ds = H5Dopen2(f, "/adjustment/points/object", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  type = H5Dget_type(ds);
  EXPECT_EQ(H5Tget_class(type), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(type), 0);
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8);
  H5Tclose(type);
  H5Dclose(ds);

  hid_t attr = H5Aopen_by_name(f, "/", "format", H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  type = H5Aget_type(attr);
  EXPECT_GT(H5Tis_variable_str(type), 0);
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8);
  space = H5Aget_space(attr);
  EXPECT_EQ(H5Sget_simple_extent_type(space), H5S_SCALAR);
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(attr);

  attr = H5Aopen_by_name(f, "/", "format_version", H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  type = H5Aget_type(attr);
  EXPECT_EQ(H5Tget_class(type), H5T_FLOAT);
  H5Tclose(type);
  H5Aclose(attr);
  H5Fclose(f);
}

TEST(ResultFileTest, UncommittedWriterLeavesNothing) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  {
    ResultFileWriter w;
    ASSERT_OK(w.Create(path));
    ASSERT_OK(w.SetStringAttribute("/", "format", "sorter-result"));
    ASSERT_OK(w.WriteTable("/t", SampleTable()));
    EXPECT_TRUE(fs::exists(path + ".tmp"));
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(ResultFileTest, CommitReplacesAnOlderFileAtomically) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  WriteSampleFile(path);
  ResultFileWriter w;
  ASSERT_OK(w.Create(path));
  ASSERT_OK(w.SetStringAttribute("/", "format", "second"));
  {
    // Until the commit, readers see the old file.
    ResultFileReader r;
    ASSERT_OK(r.Open(path));
    std::string s;
    ASSERT_OK(r.ReadStringAttribute("/", "format", &s));
    EXPECT_EQ(s, "sorter-result");
  }
  ASSERT_OK(w.Commit());
  EXPECT_EQ(w.Commit().code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(w.SetStringAttribute("/", "x", "y").code(), Status::Code::kFailedPrecondition);
  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  std::string s;
  ASSERT_OK(r.ReadStringAttribute("/", "format", &s));
  EXPECT_EQ(s, "second");
  EXPECT_FALSE(r.Exists("/scenario"));
}

TEST(ResultFileTest, ReaderErrors) {
  TempDir dir;
  ResultFileReader missing;
  EXPECT_EQ(missing.Open(dir.File("missing.h5")).code(), Status::Code::kNotFound);

  const std::string garbage = dir.File("garbage.h5");
  {
    std::ofstream f(garbage, std::ios::binary);
    for (int i = 0; i < 1000; ++i) f << "not an hdf5 file ";
  }
  ResultFileReader g;
  EXPECT_EQ(g.Open(garbage).code(), Status::Code::kCorruption);

  const std::string empty = dir.File("empty.h5");
  { std::ofstream f(empty, std::ios::binary); }
  ResultFileReader e;
  EXPECT_EQ(e.Open(empty).code(), Status::Code::kCorruption);

  // A real file cut short, as a crash mid-copy would leave it.
  const std::string truncated = dir.File("truncated.h5");
  WriteSampleFile(truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  ResultFileReader t;
  const Status ts = t.Open(truncated);
  EXPECT_EQ(ts.code(), Status::Code::kCorruption) << ts.ToString();

  ResultFileReader closed;
  std::string s;
  EXPECT_EQ(closed.ReadText("/scenario", &s).code(), Status::Code::kFailedPrecondition);
  EXPECT_FALSE(closed.Exists("/"));
}

TEST(ResultFileTest, WriteTableValidatesColumns) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  ResultFileWriter w;
  ASSERT_OK(w.Create(path));

  Table unequal;
  unequal.numeric.push_back({"a", "m", "", {1, 2, 3}});
  unequal.numeric.push_back({"b", "m", "", {1, 2}});
  EXPECT_EQ(w.WriteTable("/unequal", unequal).code(), Status::Code::kInvalidArgument);

  Table unequal_text;
  unequal_text.numeric.push_back({"a", "m", "", {1, 2, 3}});
  unequal_text.text.push_back({"t", "", {"x"}});
  EXPECT_EQ(w.WriteTable("/unequal_text", unequal_text).code(), Status::Code::kInvalidArgument);

  for (const char* bad : {"Speed", "", "a-b", "a b", "a/b", "a,b", "ü"}) {
    Table t;
    t.numeric.push_back({bad, "m", "", {1}});
    EXPECT_EQ(w.WriteTable("/bad", t).code(), Status::Code::kInvalidArgument) << "'" << bad << "'";
  }
  Table dup;
  dup.numeric.push_back({"a", "m", "", {1}});
  dup.text.push_back({"a", "", {"x"}});
  EXPECT_EQ(w.WriteTable("/dup", dup).code(), Status::Code::kInvalidArgument);

  Table nul;
  nul.text.push_back({"t", "", {std::string("a\0b", 3)}});
  EXPECT_EQ(w.WriteTable("/nul", nul).code(), Status::Code::kInvalidArgument);

  Table ok;
  ok.numeric.push_back({"a", "m", "", {1}});
  ASSERT_OK(w.WriteTable("/ok", ok));
  EXPECT_EQ(w.WriteTable("/ok", ok).code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(w.WriteTable("relative", ok).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(w.WriteText("/ok/a", "x").code(), Status::Code::kAlreadyExists);
  ASSERT_OK(w.Commit());

  // Rejected tables left nothing in the file.
  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  for (const char* g : {"/unequal", "/unequal_text", "/bad", "/dup", "/nul"}) {
    EXPECT_FALSE(r.Exists(g)) << g;
  }
  EXPECT_TRUE(r.Exists("/ok/a"));
}

TEST(ResultFileTest, AttributesOverwriteAndPathsAreChecked) {
  TempDir dir;
  const std::string path = dir.File("j.h5");
  ResultFileWriter w;
  ASSERT_OK(w.Create(path));
  ASSERT_OK(w.SetStringAttribute("/", "x", "first"));
  ASSERT_OK(w.SetNumberAttribute("/", "x", 2.0));  // a new type replaces the old attribute
  ASSERT_OK(w.WriteText("/scenario", "{}"));
  ASSERT_OK(w.SetStringAttribute("/scenario", "media_type", "application/json"));
  EXPECT_EQ(w.SetStringAttribute("/scenario/sub", "x", "y").code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(w.SetStringAttribute("/a//b", "x", "y").code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(w.SetStringAttribute("/", "x", std::string("a\0b", 3)).code(),
            Status::Code::kInvalidArgument);
  ASSERT_OK(w.Commit());
  ResultFileReader r;
  ASSERT_OK(r.Open(path));
  double d = 0;
  ASSERT_OK(r.ReadNumberAttribute("/", "x", &d));
  EXPECT_EQ(d, 2.0);
  std::string s;
  ASSERT_OK(r.ReadStringAttribute("/scenario", "media_type", &s));
  EXPECT_EQ(s, "application/json");
}

// Several jobs finish at once in one worker process; each thread writes and reads its own
// file. Also checks that HDF5's error printing stays off in threads other than the first
// (a thread-safe HDF5 keeps one error stack, with printing on, per thread).
TEST(ResultFileTest, ConcurrentWritersAndReaders) {
  TempDir dir;
  const std::string truncated = dir.File("truncated.h5");
  WriteSampleFile(truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);

  ::testing::internal::CaptureStderr();
  std::vector<std::thread> threads;
  std::vector<Status> results(4);
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      ResultFileReader bad;
      if (bad.Open(truncated).ok()) {
        results[i] = Status::Internal("truncated file opened");
        return;
      }
      for (int k = 0; k < 5; ++k) {
        const std::string path =
            dir.File("t" + std::to_string(i) + "_" + std::to_string(k) + ".h5");
        ResultFileWriter w;
        Table t = SampleTable();
        t.numeric[0].values[0] = i * 100 + k;
        Status s = w.Create(path);
        if (s.ok()) s = w.WriteTable("/a/b", t);
        if (s.ok()) s = w.Commit();
        ResultFileReader r;
        if (s.ok()) s = r.Open(path);
        Table back;
        if (s.ok()) s = r.ReadTable("/a/b", &back);
        if (s.ok() && back.numeric[0].values[0] != i * 100 + k) s = Status::Internal("mixed up");
        if (!s.ok()) {
          results[i] = s;
          return;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const std::string err = ::testing::internal::GetCapturedStderr();
  for (const Status& s : results) EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(err.find("HDF5-DIAG"), std::string::npos) << err;
}

}  // namespace
}  // namespace sorter::storage
