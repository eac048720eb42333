#include "server/auth_config.h"

#include <google/protobuf/util/json_util.h>
#include <openssl/rand.h>
#include <openssl/sha.h>

#include <fstream>
#include <set>
#include <sstream>

namespace sorter::server {
namespace {

// Names appear in job records and logs: a plain, short alphabet.
bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool IsSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (const char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

Status CheckQuotaValues(const std::string& p, const v1::TenantQuotas& q) {
  const auto non_negative = [&](const char* field, double v) {
    return v >= 0 ? Status::Ok()
                  : Status::InvalidArgument(p + ".quotas." + field + ": must be >= 0 (0 = no limit), got " +
                                            std::to_string(v));
  };
  for (const Status& s : {non_negative("max_queued_jobs", static_cast<double>(q.max_queued_jobs())),
                          non_negative("max_running_jobs", static_cast<double>(q.max_running_jobs())),
                          non_negative("max_particles", static_cast<double>(q.max_particles())),
                          non_negative("max_simulated_time", q.max_simulated_time()),
                          non_negative("max_sweep_points", static_cast<double>(q.max_sweep_points())),
                          non_negative("max_job_sphere_steps", q.max_job_sphere_steps()),
                          non_negative("max_job_flight_steps", q.max_job_flight_steps()),
                          non_negative("max_job_simulated_seconds", q.max_job_simulated_seconds()),
                          non_negative("max_job_peak_particles", static_cast<double>(q.max_job_peak_particles())),
                          non_negative("max_job_output_bytes", static_cast<double>(q.max_job_output_bytes()))}) {
    if (!s.ok()) return s;
  }
  const std::pair<const char*, double> finite[] = {{"max_simulated_time", q.max_simulated_time()},
                                                   {"max_job_sphere_steps", q.max_job_sphere_steps()},
                                                   {"max_job_flight_steps", q.max_job_flight_steps()},
                                                   {"max_job_simulated_seconds", q.max_job_simulated_seconds()}};
  for (const auto& [field, v] : finite) {
    if (!(v <= 1e30)) return Status::InvalidArgument(p + ".quotas." + field + ": must be finite");
  }
  return Status::Ok();
}

// The tokens shipped as placeholders (docker/k8s/secret.yaml) are public: a config that
// accepts one would let anyone in. Refused by hash, naming the file that ships it.
Status CheckNotPlaceholder(const std::string& field, const std::string& hash) {
  for (const char* placeholder : {"placeholder-worker-token-replace-me", "placeholder-nightly-token-replace-me"}) {
    if (hash == Sha256Hex(placeholder)) {
      return Status::InvalidArgument(field + ": is the hash of the public placeholder token \"" + placeholder +
                                     "\" of docker/k8s/secret.yaml; make real tokens (docker/make-dev-secrets.sh)");
    }
  }
  return Status::Ok();
}

std::string Hex(const unsigned char* bytes, size_t n) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) {
    out += kHex[bytes[i] >> 4];
    out += kHex[bytes[i] & 15];
  }
  return out;
}

const char kHashRule[] = ": must be 64 lowercase hex digits (the SHA-256 of the token; sorterd --hash-token TOKEN)";
const char kNameRule[] = ": must match [A-Za-z0-9_.-]{1,64}";

}  // namespace

std::string Sha256Hex(std::string_view text) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest);
  return Hex(digest, sizeof digest);
}

std::string RandomTokenHex() {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof bytes) != 1) return "";
  return Hex(bytes, sizeof bytes);
}

Status AuthConfig::Load(const std::string& path, std::unique_ptr<AuthConfig>* out) {
  std::ifstream in(path);
  if (!in) return Status::IoError("auth config " + path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  v1::AuthConfig config;
  const auto parsed = google::protobuf::util::JsonStringToMessage(text.str(), &config);
  if (!parsed.ok()) {
    return Status::InvalidArgument("auth config " + path + ": not a sorter.v1.AuthConfig in JSON: " +
                                   std::string(parsed.message()));
  }
  if (Status s = FromProto(config, out); !s.ok()) return Status::InvalidArgument("auth config " + path + ": " + s.message());
  return Status::Ok();
}

Status AuthConfig::FromProto(const v1::AuthConfig& config, std::unique_ptr<AuthConfig>* out) {
  auto result = std::unique_ptr<AuthConfig>(new AuthConfig());
  result->config_ = config;
  if (config.tenants_size() == 0) return Status::InvalidArgument("tenants: at least one tenant is required");
  std::set<std::string> names;
  for (int i = 0; i < config.tenants_size(); ++i) {
    const v1::TenantConfig& t = config.tenants(i);
    const std::string p = "tenants[" + std::to_string(i) + "]";
    if (!IsPlainName(t.name())) return Status::InvalidArgument(p + ".name" + kNameRule);
    if (!names.insert(t.name()).second) return Status::InvalidArgument(p + ".name: \"" + t.name() + "\" appears twice");
    if (t.token_sha256_size() == 0) return Status::InvalidArgument(p + ".token_sha256: at least one token hash is required");
    for (int j = 0; j < t.token_sha256_size(); ++j) {
      const std::string f = p + ".token_sha256[" + std::to_string(j) + "]";
      if (!IsSha256Hex(t.token_sha256(j))) return Status::InvalidArgument(f + kHashRule);
      if (Status s = CheckNotPlaceholder(f, t.token_sha256(j)); !s.ok()) return s;
      if (!result->tenant_by_hash_.emplace(t.token_sha256(j), i).second) {
        return Status::InvalidArgument(f + ": the same token hash is given twice");
      }
    }
    if (Status s = CheckQuotaValues(p, t.quotas()); !s.ok()) return s;
  }
  for (int i = 0; i < config.workers_size(); ++i) {
    const v1::WorkerCredential& w = config.workers(i);
    const std::string p = "workers[" + std::to_string(i) + "]";
    if (!IsPlainName(w.name())) return Status::InvalidArgument(p + ".name" + kNameRule);
    if (!IsSha256Hex(w.token_sha256())) return Status::InvalidArgument(p + ".token_sha256" + kHashRule);
    if (Status s = CheckNotPlaceholder(p + ".token_sha256", w.token_sha256()); !s.ok()) return s;
    // One token, one role: a tenant token that also leased jobs would read every tenant's.
    if (result->tenant_by_hash_.count(w.token_sha256()) > 0) {
      return Status::InvalidArgument(p + ".token_sha256: is also a tenant's token; worker tokens must differ");
    }
    result->worker_by_hash_[w.token_sha256()] = w.name();
  }
  *out = std::move(result);
  return Status::Ok();
}

void AuthConfig::AddWorkerTokenHash(const std::string& name, const std::string& token_sha256) {
  worker_by_hash_[token_sha256] = name;
}

const v1::TenantConfig* AuthConfig::TenantForToken(std::string_view token) const {
  const auto it = tenant_by_hash_.find(Sha256Hex(token));
  return it == tenant_by_hash_.end() ? nullptr : &config_.tenants(it->second);
}

bool AuthConfig::IsWorkerToken(std::string_view token) const { return worker_by_hash_.count(Sha256Hex(token)) > 0; }

}  // namespace sorter::server
