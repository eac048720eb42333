// The tenants configuration (`sorterd --auth-config FILE`, proto/sorter/v1/auth.proto):
// loading, checking, and the lookup of a bearer token. DESIGN.md §6: bearer tokens map to
// tenants; only SHA-256 hashes of tokens are kept, in the file and in memory, so neither
// the file nor a core dump of sorterd gives a token away.
//
// A token is looked up by its hash in a map: the comparison is between hashes of the
// presented token and of the real ones, so its timing reveals nothing usable about a token.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "sorter/v1/auth.pb.h"
#include "storage/status.h"

namespace sorter::server {

// Lowercase hex SHA-256 of `text` (64 characters), as the config stores tokens.
std::string Sha256Hex(std::string_view text);

// 32 random bytes from OpenSSL's CSPRNG as 64 hex digits: the token sorterd gives its
// local workers. "" if the generator fails.
std::string RandomTokenHex();

class AuthConfig {
 public:
  // Reads FILE (protobuf JSON of v1::AuthConfig) and checks it: every error names the
  // field, e.g. "tenants[1].token_sha256[0]: must be 64 lowercase hex digits".
  static Status Load(const std::string& path, std::unique_ptr<AuthConfig>* out);
  // Checks an already parsed config (the same rules as Load).
  static Status FromProto(const v1::AuthConfig& config, std::unique_ptr<AuthConfig>* out);

  // Adds a worker token by its hash; sorterd gives its local workers a fresh random token
  // this way at every start. Call before the server starts (not thread-safe).
  void AddWorkerTokenHash(const std::string& name, const std::string& token_sha256);

  // The tenant owning `token`, or null. Thread-safe (the maps are read-only once serving).
  const v1::TenantConfig* TenantForToken(std::string_view token) const;
  // Whether `token` is a worker token.
  bool IsWorkerToken(std::string_view token) const;

 private:
  v1::AuthConfig config_;
  std::map<std::string, int> tenant_by_hash_;       // token hash -> index into config_.tenants
  std::map<std::string, std::string> worker_by_hash_;  // token hash -> worker credential name
};

}  // namespace sorter::server
