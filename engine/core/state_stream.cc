#include "engine/core/state_stream.h"

#include <sstream>

#include "engine/core/version.h"

namespace sorter::engine {
namespace {

constexpr char kMagic[8] = {'S', 'R', 'T', 'S', 'T', 'A', 'T', 'E'};
constexpr uint32_t kByteOrderMark = 0x01020304;

}  // namespace

uint64_t StateChecksum(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

StateWriter::StateWriter(std::string_view kind) {
  Raw(kMagic, sizeof kMagic);
  Pod<uint32_t>(kStateFormatVersion);
  Pod<uint32_t>(kByteOrderMark);
  String(kind);
}

void StateWriter::Rng(const std::mt19937_64& rng) {
  std::ostringstream text;
  text << rng;
  String(text.str());
}

std::string StateWriter::Finish() {
  const uint64_t sum = StateChecksum(bytes_);
  Raw(&sum, sizeof sum);
  return std::move(bytes_);
}

EngineError StateReader::Open(std::string_view bytes, std::string_view kind, StateReader* out) {
  *out = StateReader();
  if (bytes.size() < sizeof kMagic + 2 * sizeof(uint32_t) + 2 * sizeof(uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return EngineError::Invalid("state: not a sorter state (no SRTSTATE header)");
  }
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  out->data_ = bytes;
  out->pos_ = sizeof kMagic;
  out->end_ = bytes.size() - sizeof stored;
  uint32_t version = 0, order = 0;
  out->Pod(&version);
  out->Pod(&order);
  if (order != kByteOrderMark) return EngineError::Invalid("state: written on a host of the other byte order");
  if (version != kStateFormatVersion) {
    return EngineError::Invalid("state: format version " + std::to_string(version) + ", this engine reads " +
                                std::to_string(kStateFormatVersion));
  }
  if (StateChecksum(bytes.substr(0, out->end_)) != stored) {
    return EngineError::Invalid("state: checksum mismatch (the bytes are damaged or truncated)");
  }
  std::string stored_kind;
  if (!out->String(&stored_kind)) return out->error();
  if (stored_kind != kind) {
    return EngineError::Invalid("state: holds a '" + stored_kind + "' state, expected '" + std::string(kind) + "'");
  }
  return EngineError::Ok();
}

bool StateReader::Fail(const std::string& message) {
  if (error_.empty()) error_ = message.empty() ? "failed" : message;
  return false;
}

EngineError StateReader::error() const {
  if (error_.empty()) return EngineError::Ok();
  return EngineError::Invalid("state: " + error_ + (section_.empty() ? "" : " (in section '" + section_ + "')"));
}

EngineError StateReader::Finish() {
  if (ok() && pos_ != end_) Fail(std::to_string(end_ - pos_) + " bytes left over after the last field");
  return error();
}

bool StateReader::Raw(void* p, size_t n) {
  if (!ok()) return false;
  if (n > end_ - pos_) return Fail("truncated: " + std::to_string(n) + " bytes wanted, " +
                                   std::to_string(end_ - pos_) + " left");
  std::memcpy(p, data_.data() + pos_, n);
  pos_ += n;
  return true;
}

bool StateReader::Bool(bool* value) {
  uint8_t b = 0;
  if (!Pod(&b)) return false;
  if (b > 1) return Fail("a boolean holds " + std::to_string(b));
  *value = b == 1;
  return true;
}

bool StateReader::Size(size_t* n, size_t element_bytes) {
  uint64_t v = 0;
  if (!Pod(&v)) return false;
  if (element_bytes == 0) element_bytes = 1;
  if (v > remaining() / element_bytes) {
    return Fail("a count of " + std::to_string(v) + " does not fit the " + std::to_string(remaining()) +
                " bytes left");
  }
  *n = static_cast<size_t>(v);
  return true;
}

bool StateReader::String(std::string* s) {
  size_t n = 0;
  if (!Size(&n)) return false;
  s->resize(n);
  return n == 0 || Raw(s->data(), n);
}

bool StateReader::Section(std::string_view tag) {
  std::string got;
  if (!String(&got)) return false;
  if (got != tag) return Fail("expected section '" + std::string(tag) + "', found '" + got.substr(0, 64) + "'");
  section_ = got;
  return true;
}

bool StateReader::Rng(std::mt19937_64* rng) {
  std::string text;
  if (!String(&text)) return false;
  std::istringstream in(text);
  std::mt19937_64 r;
  in >> r;
  if (in.fail()) return Fail("the random generator's state does not parse");
  *rng = r;
  return true;
}

void WriteVersionedSection(StateWriter* w, std::string_view tag, uint32_t layout_version) {
  w->Section(tag);
  w->String(kEngineVersion);
  w->Pod(layout_version);
}

bool ReadVersionedSection(StateReader* r, std::string_view tag, std::string_view what, uint32_t layout_version,
                          std::string* engine_version) {
  uint32_t version = 0;
  if (!r->Section(tag) || !r->String(engine_version) || !r->Pod(&version)) return false;
  if (*engine_version != kEngineVersion) {
    return r->Fail("written by engine " + *engine_version + ", this is engine " + kEngineVersion);
  }
  if (version != layout_version) {
    return r->Fail(std::string(what) + " state layout " + std::to_string(version) + ", this engine reads " +
                   std::to_string(layout_version));
  }
  return true;
}

}  // namespace sorter::engine
