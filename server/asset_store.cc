#include "server/asset_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "scenario/asset_policy.h"
#include "server/auth_config.h"

namespace sorter::server {
namespace {

Status ErrnoStatus(const std::string& what) { return Status::IoError(what + ": " + std::strerror(errno)); }

}  // namespace

std::string AssetStore::TenantDir(const std::string& tenant) const {
  return root_ + "/" + Sha256Hex(tenant).substr(0, 32);
}

std::string AssetStore::PathOf(const std::string& tenant, const std::string& digest) const {
  return TenantDir(tenant) + "/" + (digest.size() > 7 ? digest.substr(7) : std::string());
}

bool AssetStore::Has(const std::string& tenant, const std::string& digest) const {
  if (!scenario::IsAssetDigest(digest)) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(PathOf(tenant, digest), ec);
}

int64_t AssetStore::TenantBytes(const std::string& tenant) const {
  int64_t total = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(TenantDir(tenant), ec)) {
    std::error_code size_ec;
    const auto size = entry.file_size(size_ec);
    if (!size_ec) total += static_cast<int64_t>(size);
  }
  return total;
}

Status AssetStore::Put(const std::string& tenant, const std::string& bytes, std::string* digest) {
  *digest = scenario::AssetDigestOf(bytes);
  if (Has(tenant, *digest)) return Status::Ok();
  std::error_code ec;
  std::filesystem::create_directories(TenantDir(tenant), ec);
  if (ec) return Status::IoError("assets folder " + TenantDir(tenant) + ": " + ec.message());
  const std::string path = PathOf(tenant, *digest);
  // Two uploads of the same bytes may race: each writes its own temporary file, and the
  // second rename replaces the first's identical file.
  const std::string tmp = path + "." + RandomTokenHex().substr(0, 16) + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return ErrnoStatus("create " + tmp);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const Status s = ErrnoStatus("write " + tmp);
      ::close(fd);
      ::unlink(tmp.c_str());
      return s;
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const Status s = ErrnoStatus("sync " + tmp);
    ::unlink(tmp.c_str());
    return s;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const Status s = ErrnoStatus("rename " + tmp);
    ::unlink(tmp.c_str());
    return s;
  }
  return Status::Ok();
}

}  // namespace sorter::server
