#include "engine/geometry/stl_reader.h"

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

namespace sorter::engine::geometry {
namespace {

// Binary STL is little-endian; we read floats by memcpy, which needs a little-endian host.
static_assert(std::endian::native == std::endian::little, "binary STL reader assumes a little-endian host");

constexpr std::size_t kHeaderSize = 84;
constexpr std::size_t kRecordSize = 50;

bool StartsWithSolid(std::string_view b) {
  std::size_t i = 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  return b.substr(i, 5) == "solid";
}

Status ParseBinary(std::string_view b, std::string_view source, double scale, TriangleSoup* soup) {
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  soup->resize(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = b.data() + kHeaderSize + kRecordSize * t;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 + 12 * k, 12);  // skip the stored normal
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(xyz[i])) {
          return Status::InvalidArgument(std::string(source) + ": triangle " + std::to_string(t) + ": corner " +
                                         std::to_string(k) + " has a non-finite coordinate");
        }
        (*soup)[t][k][i] = scale * static_cast<double>(xyz[i]);
      }
    }
  }
  return Status::Ok();
}

// Whitespace tokenizer that knows its line, for error messages.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : s_(text) {}
  bool Next(std::string_view* tok) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    *tok = s_.substr(start, pos_ - start);
    return true;
  }
  void SkipLine() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  int line() const { return line_; }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

Status ParseAscii(std::string_view b, std::string_view source, double scale, TriangleSoup* soup) {
  Tokens tok(b);
  std::string_view w;
  const auto where = [&] { return std::string(source) + " line " + std::to_string(tok.line()) + ": "; };
  const auto expect = [&](std::string_view word) -> Status {
    if (!tok.Next(&w)) return Status::Corruption(where() + "unexpected end of file, expected '" + std::string(word) + "'");
    if (w != word) {
      return Status::Corruption(where() + "expected '" + std::string(word) + "', found '" + std::string(w) + "'");
    }
    return Status::Ok();
  };
  const auto number = [&](double* v) -> Status {
    if (!tok.Next(&w)) return Status::Corruption(where() + "unexpected end of file, expected a number");
    // from_chars does not accept a leading '+', which some exporters write.
    std::string_view digits = (!w.empty() && w[0] == '+') ? w.substr(1) : w;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), *v);
    if (r.ec != std::errc() || r.ptr != digits.data() + digits.size()) {
      return Status::Corruption(where() + "'" + std::string(w) + "' is not a number");
    }
    return Status::Ok();
  };
  if (Status s = expect("solid"); !s.ok()) return s;
  tok.SkipLine();  // the solid's name, possibly several words or none
  for (;;) {
    if (!tok.Next(&w)) return Status::Corruption(where() + "unexpected end of file, expected 'facet' or 'endsolid'");
    if (w == "endsolid") break;
    if (w != "facet") return Status::Corruption(where() + "expected 'facet' or 'endsolid', found '" + std::string(w) + "'");
    const std::size_t t = soup->size();
    std::array<Eigen::Vector3d, 3> corners;
    double ignored;
    if (Status s = expect("normal"); !s.ok()) return s;
    for (int i = 0; i < 3; ++i)
      if (Status s = number(&ignored); !s.ok()) return s;
    if (Status s = expect("outer"); !s.ok()) return s;
    if (Status s = expect("loop"); !s.ok()) return s;
    for (int k = 0; k < 3; ++k) {
      if (Status s = expect("vertex"); !s.ok()) return s;
      for (int i = 0; i < 3; ++i) {
        double v;
        if (Status s = number(&v); !s.ok()) return s;
        if (!std::isfinite(v)) {
          return Status::InvalidArgument(where() + "triangle " + std::to_string(t) + ": corner " + std::to_string(k) +
                                         " has a non-finite coordinate");
        }
        corners[k][i] = scale * v;
      }
    }
    if (Status s = expect("endloop"); !s.ok()) return s;
    if (Status s = expect("endfacet"); !s.ok()) return s;
    soup->push_back(corners);
  }
  return Status::Ok();
}

}  // namespace

StlReadOptions DefaultStlReadOptions() { return StlReadOptions{}; }

Status ParseStl(std::string_view bytes, std::string_view source, const StlReadOptions& options,
                WallProperties properties, TriangleMesh* out) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    return Status::InvalidArgument(std::string(source) + ": scale must be a finite value > 0");
  }
  TriangleSoup soup;
  Status s;
  bool binary_size = false;
  if (bytes.size() >= kHeaderSize) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary_size = bytes.size() == kHeaderSize + kRecordSize * static_cast<std::uint64_t>(n);
  }
  if (binary_size) {
    s = ParseBinary(bytes, source, options.scale, &soup);
  } else if (StartsWithSolid(bytes)) {
    s = ParseAscii(bytes, source, options.scale, &soup);
  } else if (bytes.size() < kHeaderSize) {
    return Status::Corruption(std::string(source) + ": " + std::to_string(bytes.size()) +
                              " bytes is too short for a binary STL (84-byte header) and it is not ASCII STL");
  } else {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    return Status::Corruption(std::string(source) + ": binary STL header declares " + std::to_string(n) +
                              " triangles, which needs " + std::to_string(kHeaderSize + kRecordSize * std::uint64_t{n}) +
                              " bytes, but the file has " + std::to_string(bytes.size()) + " (truncated?)");
  }
  if (!s.ok()) return s;
  TriangleMesh mesh;
  s = BuildMeshFromSoup(soup, options.mesh, std::move(properties), &mesh);
  if (!s.ok()) return Status{s.code, std::string(source) + ": " + s.message};
  *out = std::move(mesh);
  return Status::Ok();
}

Status ReadStlFile(const std::filesystem::path& path, const StlReadOptions& options, WallProperties properties,
                   TriangleMesh* out) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::NotFound(path.string() + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError(path.string() + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::IoError(path.string() + ": read failed");
  return ParseStl(bytes, path.string(), options, std::move(properties), out);
}

}  // namespace sorter::engine::geometry
