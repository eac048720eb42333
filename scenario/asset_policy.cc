#include "scenario/asset_policy.h"

#include <openssl/sha.h>
#include <sys/stat.h>

#include <climits>
#include <cstdlib>
#include <memory>

namespace sorter::scenario {
namespace {

// realpath(3) into a std::string; false when the path does not resolve.
bool RealPath(const std::string& path, std::string* out) {
  std::unique_ptr<char, decltype(&std::free)> p(::realpath(path.c_str(), nullptr), &std::free);
  if (p == nullptr) return false;
  *out = p.get();
  return true;
}

std::string UnderFolderRule(const AssetPolicy& policy) {
  return "must name a regular file of at most " + std::to_string(policy.max_bytes >> 20) +
         " MiB in this server's asset folder, as a relative path that stays inside it";
}

}  // namespace

bool MakeAssetFolderPolicy(const std::string& folder, int64_t max_bytes, AssetPolicy* out, std::string* error) {
  std::string resolved;
  struct stat st {};
  if (!RealPath(folder, &resolved) || ::stat(resolved.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    *error = "--asset-dir " + folder + ": not a directory";
    return false;
  }
  if (max_bytes <= 0) {
    *error = "--max-asset-bytes: must be > 0";
    return false;
  }
  out->mode = AssetPolicy::Mode::kUnderFolder;
  out->folder = resolved;
  out->max_bytes = max_bytes;
  return true;
}

bool ResolveAssetPath(const AssetPolicy& policy, const std::string& field, const std::string& given,
                      std::string* resolved, std::string* error) {
  switch (policy.mode) {
    case AssetPolicy::Mode::kAnyPath:
      *resolved = given;
      return true;
    case AssetPolicy::Mode::kNoPaths:
      *error = field + ": server file paths are not accepted (this server has no asset folder); send the content "
                       "instead (a mesh as stl_text)";
      return false;
    case AssetPolicy::Mode::kUnderFolder: break;
  }
  // Every refusal below gives the same message, so that a probe learns nothing about the
  // file: not whether it exists, nor its type or size.
  const std::string rule = field + ": " + UnderFolderRule(policy);
  if (given.empty() || given.size() > 4096 || given.front() == '/' || given.find('\0') != std::string::npos) {
    *error = rule;
    return false;
  }
  std::string real;
  struct stat st {};
  const std::string prefix = policy.folder + "/";
  if (!RealPath(policy.folder + "/" + given, &real) || real.compare(0, prefix.size(), prefix) != 0 ||
      ::stat(real.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > policy.max_bytes) {
    *error = rule;
    return false;
  }
  *resolved = real;
  return true;
}

std::string AssetDigestOf(const std::string& bytes) {
  unsigned char sha[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), sha);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "sha256:";
  for (const unsigned char b : sha) {
    out += kHex[b >> 4];
    out += kHex[b & 15];
  }
  return out;
}

bool IsAssetDigest(const std::string& s) {
  if (s.size() != 7 + 64 || s.compare(0, 7, "sha256:") != 0) return false;
  for (size_t i = 7; i < s.size(); ++i) {
    const char c = s[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

std::vector<std::pair<std::string, std::string>> AssetsOf(const v1::Scenario& s) {
  std::vector<std::pair<std::string, std::string>> out;
  if (s.has_scene()) {
    for (int i = 0; i < s.scene().meshes_size(); ++i) {
      const v1::SceneMesh& m = s.scene().meshes(i);
      if (m.source_case() == v1::SceneMesh::kStlAsset) {
        out.emplace_back("spec.scenario.scene.meshes[" + std::to_string(i) + "].stl_asset", m.stl_asset());
      }
    }
  }
  if (!s.jet().grid_asset().empty()) out.emplace_back("spec.scenario.jet.grid_asset", s.jet().grid_asset());
  return out;
}

bool ResolveAssetDigest(const AssetPolicy& policy, const std::string& field, const std::string& digest,
                        std::string* resolved, std::string* error) {
  resolved->clear();
  if (!policy.load) return true;
  const auto it = policy.fetched.find(digest);
  if (it == policy.fetched.end()) {
    *error = field + ": asset " + digest.substr(0, 80) + " was not fetched for this run";
    return false;
  }
  *resolved = it->second;
  return true;
}

}  // namespace sorter::scenario
