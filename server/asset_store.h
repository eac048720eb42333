// Tenants' assets (proto/sorter/v1/asset.proto): content uploaded once and named by its
// SHA-256 digest. Stored as DIR/assets/<tenant key>/<64 hex digits>, one folder per tenant
// (the key is a hash of the tenant's name, so no name can reach outside the folder), so a
// tenant can name only what it uploaded itself. Written through a temporary file, fsynced
// and renamed: a crash leaves the asset whole or absent, and uploading the same bytes
// twice stores them once.
#pragma once

#include <cstdint>
#include <string>

#include "storage/status.h"

namespace sorter::server {

class AssetStore {
 public:
  AssetStore(std::string root, int64_t max_bytes) : root_(std::move(root)), max_bytes_(max_bytes) {}

  int64_t max_bytes() const { return max_bytes_; }
  // Stores `bytes` for `tenant`; *digest = "sha256:<hex>".
  Status Put(const std::string& tenant, const std::string& bytes, std::string* digest);
  // Whether `tenant` uploaded `digest` (a well-formed "sha256:<hex>").
  bool Has(const std::string& tenant, const std::string& digest) const;
  // Bytes of the tenant's stored assets (its folder walked; temporary files of uploads in
  // progress count too, they are on the disk).
  int64_t TenantBytes(const std::string& tenant) const;
  // The file of the asset (whether or not it exists).
  std::string PathOf(const std::string& tenant, const std::string& digest) const;

 private:
  std::string TenantDir(const std::string& tenant) const;

  const std::string root_;
  const int64_t max_bytes_;
};

}  // namespace sorter::server
